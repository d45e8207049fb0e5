// The answer messages of one tracked frame, built from its FrameOutcome: pure functions, no node
// handles, so every field is unit-tested without a master.
#pragma once

#include <optional>

#include <geometry_msgs/PolygonStamped.h>
#include <opencv_apps/RotatedRectStamped.h>
#include <std_msgs/Header.h>

#include "request_queue.hpp"
#include "sht_tracker/TrackedObject.h"
#include "sht_tracker/TrackedObjectArray.h"
#include "tracking_session.hpp"

namespace sht_tracker {

/// ~tracks: one TrackedObject per answer of the outcome, in its order, each with the frame's
/// header, the queue time `queue_ms` (arrival to the worker taking it), the outcome's counters
/// and `input`'s; the request errors ("target <id>: <text>", "; " between them) on the array
/// and each target's own on its object. processing_ms and debug_published are left 0.
TrackedObjectArray tracksMessage(const FrameOutcome& outcome, const std_msgs::Header& header,
                                 double queue_ms, const InputCounters& input);

/// True when the outcome is published on ~track: every first answer, and a catch-up that
/// tracked target 1 again.
bool publishesTrack(const FrameOutcome& outcome);

/// ~track: target 1's object of `tracks`, or, when the outcome has no answer for target 1, a
/// NO_TARGET message for it carrying the frame's error (with the overlay bit when
/// `overlay_published`: that image concerns every target).
TrackedObject trackMessage(const FrameOutcome& outcome, const TrackedObjectArray& tracks,
                           double queue_ms, const InputCounters& input, bool overlay_published);

/// ~polygon: target 1's quadrilateral, whenever it has an estimate (whatever its status).
std::optional<geometry_msgs::PolygonStamped> polygonMessage(const TrackedObject& track);

/// ~track_box: target 1's box, only when this frame was tracked or initialised here with
/// status TRACKING (CamShift's consumers have no status: a rejected frame's or a doubtful box
/// would be taken as the target).
std::optional<opencv_apps::RotatedRectStamped> trackBoxMessage(const FrameOutcome& outcome,
                                                               const std_msgs::Header& header);

/// The same processing time on every object and on ~track, so that target 1's message is the
/// same on either topic.
void setProcessingMs(double ms, TrackedObjectArray* tracks, TrackedObject* track);

}  // namespace sht_tracker
