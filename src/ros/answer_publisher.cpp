#include "answer_publisher.hpp"

#include <geometry_msgs/PolygonStamped.h>
#include <opencv_apps/RotatedRectStamped.h>

#include "messages.hpp"
#include "sht_tracker/TrackedObject.h"
#include "sht_tracker/TrackedObjectArray.h"

namespace sht_tracker {

void AnswerPublisher::advertise(ros::NodeHandle& pnh) {
  track_ = pnh.advertise<TrackedObject>("track", 10);
  tracks_ = pnh.advertise<TrackedObjectArray>("tracks", 10);
  polygon_ = pnh.advertise<geometry_msgs::PolygonStamped>("polygon", 10);
  track_box_ = pnh.advertise<opencv_apps::RotatedRectStamped>("track_box", 10);
}

void AnswerPublisher::publish(const BufferedFrame& frame, const FrameOutcome& outcome,
                              const DebugPlan& plan, const InputCounters& input,
                              DiagnosticState* state, DiagnosticsReporter* diagnostics) {
  const double queue_ms = (outcome.start - frame.arrival).toSec() * 1e3;
  TrackedObjectArray tracks = tracksMessage(outcome, frame.header, queue_ms, input);
  for (size_t i = 0; i < tracks.objects.size(); ++i) {
    tracks.objects[i].debug_published = debugBits(plan, int(i));
  }
  // ~track: target 1 on every first answer (NO_TARGET without it), and its second answers.
  const bool publish_track = publishesTrack(outcome);
  TrackedObject track = trackMessage(outcome, tracks, queue_ms, input, plan.overlay);
  state->recordAnswer(tracks, publish_track ? &track : nullptr, outcome.frame_error);
  if (publish_track && polygon_.getNumSubscribers() > 0) {
    if (const auto polygon = polygonMessage(track)) polygon_.publish(*polygon);
  }
  if (publish_track && track_box_.getNumSubscribers() > 0) {
    if (const auto box = trackBoxMessage(outcome, frame.header)) track_box_.publish(*box);
  }
  setProcessingMs((ros::WallTime::now() - outcome.start).toSec() * 1e3, &tracks, &track);
  tracks_.publish(tracks);
  if (publish_track) {
    track_.publish(track);
    diagnostics->tick(track.header.stamp);
  }
}

}  // namespace sht_tracker
