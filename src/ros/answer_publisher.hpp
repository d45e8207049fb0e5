// The nodelet's answer topics (~track, ~tracks, ~polygon, ~track_box): one frame's answers,
// built from its FrameOutcome (messages.hpp) and published before anything else is done with
// the frame.
#pragma once

#include <string>

#include <ros/node_handle.h>
#include <ros/publisher.h>

#include "debug_images.hpp"
#include "diagnostics.hpp"
#include "diagnostics_reporter.hpp"
#include "request_queue.hpp"
#include "tracking_session.hpp"

namespace sht_tracker {

class AnswerPublisher {
 public:
  void advertise(ros::NodeHandle& pnh);
  std::string trackTopic() const { return track_.getTopic(); }
  /// Publishes the answers of `outcome` (the debug images of `plan` announced in their
  /// debug_published bits; `input`: the queue's counters) and records them in `state`; a
  /// ~track message ticks `diagnostics`' rate check.
  void publish(const BufferedFrame& frame, const FrameOutcome& outcome, const DebugPlan& plan,
               const InputCounters& input, DiagnosticState* state,
               DiagnosticsReporter* diagnostics);

 private:
  ros::Publisher track_, tracks_, polygon_, track_box_;
};

}  // namespace sht_tracker
