#include "messages.hpp"

#include <algorithm>

#include "conversions.hpp"

namespace sht_tracker {
namespace {

TrackedObject objectOf(const FrameOutcome& o, const TargetAnswer& a, const std::string& error,
                       const std_msgs::Header& header, double queue_ms,
                       const InputCounters& input) {
  TrackedObject msg;
  msg.header = header;
  msg.target_id = uint32_t(a.id);
  msg.queue_ms = queue_ms;
  msg.retracked = !o.first;
  msg.init_frame = a.init_frame;
  msg.error = error;
  for (const TargetError& e : o.init_errors) {
    if (e.id == uint32_t(a.id)) msg.init_error += (msg.init_error.empty() ? "" : "; ") + e.text;
  }
  fillTrackedObject(a.result, a.frame_size, a.result.status != sht::TrackStatus::kNoTarget, &msg);
  if (!a.updated) msg.search_case = TrackedObject::SEARCH_NONE;
  msg.track_id = a.track_id;
  msg.frames_processed = o.frames_processed;
  msg.frames_rejected = o.frames_rejected;
  msg.frames_retracked = o.frames_retracked;
  msg.frames_received = input.received;
  msg.frames_dropped = input.dropped;
  msg.frames_evicted = input.evicted;
  return msg;
}

}  // namespace

TrackedObjectArray tracksMessage(const FrameOutcome& outcome, const std_msgs::Header& header,
                                 double queue_ms, const InputCounters& input) {
  TrackedObjectArray array;
  array.header = header;
  array.retracked = !outcome.first;
  array.remove_error = outcome.remove_error;
  for (const TargetError& e : outcome.init_errors) {
    array.init_error += (array.init_error.empty() ? "target " : "; target ") +
                        std::to_string(e.id) + ": " + e.text;
  }
  for (const TargetAnswer& a : outcome.answers) {
    array.objects.push_back(objectOf(outcome, a, a.error, header, queue_ms, input));
  }
  return array;
}

bool publishesTrack(const FrameOutcome& outcome) {
  return outcome.first || std::find(outcome.retracked.begin(), outcome.retracked.end(), 1) !=
                              outcome.retracked.end();
}

TrackedObject trackMessage(const FrameOutcome& outcome, const TrackedObjectArray& tracks,
                           double queue_ms, const InputCounters& input, bool overlay_published) {
  for (const TrackedObject& msg : tracks.objects) {
    if (msg.target_id == 1) return msg;
  }
  TrackedObject track =
      objectOf(outcome, outcome.target1, outcome.frame_error, tracks.header, queue_ms, input);
  if (overlay_published) track.debug_published |= TrackedObject::DEBUG_OVERLAY;
  return track;
}

std::optional<geometry_msgs::PolygonStamped> polygonMessage(const TrackedObject& track) {
  if (track.status == TrackedObject::STATUS_NO_TARGET) return std::nullopt;
  geometry_msgs::PolygonStamped poly;
  poly.header = track.header;
  for (const auto& c : track.corners) {
    geometry_msgs::Point32 p;
    p.x = float(c.x);
    p.y = float(c.y);
    poly.polygon.points.push_back(p);
  }
  return poly;
}

std::optional<opencv_apps::RotatedRectStamped> trackBoxMessage(const FrameOutcome& outcome,
                                                               const std_msgs::Header& header) {
  for (const TargetAnswer& a : outcome.answers) {
    if (a.id != 1 || !(a.updated || a.init_frame) ||
        a.result.status != sht::TrackStatus::kTracking) {
      continue;
    }
    opencv_apps::RotatedRectStamped box;
    box.header = header;
    box.rect = toRotatedRect(a.result);
    return box;
  }
  return std::nullopt;
}

void setProcessingMs(double ms, TrackedObjectArray* tracks, TrackedObject* track) {
  for (TrackedObject& msg : tracks->objects) msg.processing_ms = ms;
  track->processing_ms = ms;
}

}  // namespace sht_tracker
