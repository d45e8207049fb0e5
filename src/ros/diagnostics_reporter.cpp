#include "diagnostics_reporter.hpp"

#include <algorithm>
#include <utility>

namespace sht_tracker {

void DiagnosticsReporter::start(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& name,
                                const std::string& track_topic,
                                const DiagnosticThresholds& thresholds, DiagnosticState* answers,
                                InputSide input) {
  thresholds_ = thresholds;
  answers_ = answers;
  input_ = std::move(input);
  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, name);
  updater_->setHardwareID("none");  // a software component, no device
  updater_->add("tracker", this, &DiagnosticsReporter::task);
  track_ = std::make_unique<diagnostic_updater::TopicDiagnostic>(
      track_topic, *updater_,
      diagnostic_updater::FrequencyStatusParam(&thresholds_.min_rate, &thresholds_.max_rate, 0.1,
                                               5),
      diagnostic_updater::TimeStampStatusParam(-1.0, thresholds_.max_delay));
  timer_ = nh.createWallTimer(ros::WallDuration(std::max(0.01, updater_->getPeriod())),
                              [this](const ros::WallTimerEvent&) { updater_->force_update(); });
}

void DiagnosticsReporter::tick(const ros::Time& stamp) {
  if (track_) track_->tick(stamp);
}

void DiagnosticsReporter::stop() { timer_.stop(); }

void DiagnosticsReporter::task(diagnostic_updater::DiagnosticStatusWrapper& status) {
  DiagnosticSnapshot s;
  input_(&s);
  answers_->report(&s);
  fillDiagnostics(s, thresholds_, &status);
}

}  // namespace sht_tracker
