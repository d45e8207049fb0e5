// The nodelet's /diagnostics: a diagnostic_updater on a wall-clock timer (a stopped camera or a
// paused bag must still be reported) with the status task "tracker" (diagnostics.hpp) and the
// ~track topic's rate and stamp delay.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <ros/node_handle.h>

#include "diagnostics.hpp"

namespace sht_tracker {

class DiagnosticsReporter {
 public:
  /// Fills the input side of a report (frames, buffer, request errors).
  using InputSide = std::function<void(DiagnosticSnapshot*)>;

  /// Starts reporting every ~diagnostic_period (diagnostic_updater reads it) under `name`, with
  /// `thresholds` (kept here: the rate check reads them) and the answers' state `answers`.
  void start(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& name,
             const std::string& track_topic, const DiagnosticThresholds& thresholds,
             DiagnosticState* answers, InputSide input);
  /// A ~track message was published.
  void tick(const ros::Time& stamp);
  /// Stops the timer: no report runs after it returns.
  void stop();

 private:
  void task(diagnostic_updater::DiagnosticStatusWrapper& status);

  DiagnosticThresholds thresholds_;
  DiagnosticState* answers_ = nullptr;
  InputSide input_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::unique_ptr<diagnostic_updater::TopicDiagnostic> track_;
  ros::WallTimer timer_;
};

}  // namespace sht_tracker
