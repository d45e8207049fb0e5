#include "diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <diagnostic_msgs/DiagnosticStatus.h>

namespace sht_tracker {
namespace {

using diagnostic_msgs::DiagnosticStatus;

std::string format(const char* fmt, double a, double b = 0.0) {
  char text[200];
  std::snprintf(text, sizeof(text), fmt, a, b);
  return text;
}

// The targets' low confidence and losses (named by id when there are `several`) into
// *warnings; returns the ids tracking ("1, 2").
std::string targetWarnings(const DiagnosticSnapshot& s, bool several,
                           std::vector<std::string>* warnings) {
  if (!several) {
    if (s.status == sht::TrackStatus::kLost) {
      warnings->push_back(format("target lost (confidence %.2f)", s.confidence));
    } else if (s.status == sht::TrackStatus::kLowConfidence) {
      warnings->push_back(format("low confidence (%.2f)", s.confidence));
    }
  }
  std::string tracked;
  for (const TargetDiagnostic& t : s.targets) {
    const std::string id = std::to_string(t.id);
    if (several && t.status == sht::TrackStatus::kLost) {
      warnings->push_back(format(("target " + id + " lost (confidence %.2f)").c_str(), t.confidence));
    } else if (several && t.status == sht::TrackStatus::kLowConfidence) {
      warnings->push_back(
          format(("target " + id + " low confidence (%.2f)").c_str(), t.confidence));
    } else if (t.status == sht::TrackStatus::kTracking) {
      tracked += (tracked.empty() ? "" : ", ") + id;
    }
  }
  return tracked;
}

std::string okMessage(const DiagnosticSnapshot& s, bool several, const std::string& tracked) {
  if (several && !tracked.empty()) {
    return (tracked.find(',') == std::string::npos ? "tracking target " : "tracking targets ") +
           tracked;
  }
  if (!several && s.status == sht::TrackStatus::kTracking) return "tracking";
  return "no target (waiting for an init)";
}

}  // namespace

std::vector<std::string> DiagnosticThresholds::validate() const {
  std::vector<std::string> problems;
  auto check = [&](const char* name, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      std::ostringstream os;
      os << "~" << name << " = " << v << " is outside [" << lo << ", " << hi << "]";
      problems.push_back(os.str());
    }
  };
  check("diagnostics_timeout", timeout, 0.01, 1e6);
  check("diagnostics_max_drop_rate", max_drop_rate, 0.0, 1.0);
  check("diagnostics_min_rate", min_rate, 0.0, 1e6);
  check("diagnostics_max_rate", max_rate, 0.0, 1e6);
  check("diagnostics_max_delay", max_delay, 0.0, 1e6);
  if (problems.empty() && max_rate < min_rate) {
    std::ostringstream os;
    os << "~diagnostics_max_rate = " << max_rate << " is below ~diagnostics_min_rate = "
       << min_rate;
    problems.push_back(os.str());
  }
  return problems;
}

DiagnosticSummary summarizeDiagnostics(const DiagnosticSnapshot& s, const DiagnosticThresholds& t) {
  std::vector<std::string> errors, warnings;
  if (s.seconds_since_frame > t.timeout) {
    errors.push_back(format(s.any_frame ? "no frame received for %.1f s (~diagnostics_timeout %g s)"
                                        : "no frame received since start-up %.1f s ago "
                                          "(~diagnostics_timeout %g s)",
                            s.seconds_since_frame, t.timeout));
  }
  if (s.rejected_since_report > 0) {
    std::ostringstream os;
    os << s.rejected_since_report << " frame" << (s.rejected_since_report == 1 ? "" : "s")
       << " rejected since the last report: " << s.last_error;
    errors.push_back(os.str());
  }
  // One target: the messages of the single-target nodelet; several: each names its id.
  const bool several = std::any_of(s.targets.begin(), s.targets.end(),
                                   [](const TargetDiagnostic& t) { return t.id != 1; });
  const std::string tracked = targetWarnings(s, several, &warnings);
  if (s.received_since_report > 0) {
    const double rate = double(s.dropped_since_report) / double(s.received_since_report);
    if (rate > t.max_drop_rate) {
      warnings.push_back(format("%.0f%% of the frames since the last report dropped "
                                "(~diagnostics_max_drop_rate %.0f%%): tracking is slower than "
                                "the frame rate",
                                100.0 * rate, 100.0 * t.max_drop_rate));
    }
  }
  DiagnosticSummary out;
  const std::vector<std::string>* reasons = nullptr;
  if (!errors.empty()) {
    out.level = DiagnosticStatus::ERROR;
    reasons = &errors;
  } else if (!warnings.empty()) {
    out.level = DiagnosticStatus::WARN;
    reasons = &warnings;
  } else {
    out.level = DiagnosticStatus::OK;
    out.message = okMessage(s, several, tracked);
    return out;
  }
  for (size_t i = 0; i < reasons->size(); ++i) out.message += (i ? "; " : "") + (*reasons)[i];
  return out;
}

void fillDiagnostics(const DiagnosticSnapshot& s, const DiagnosticThresholds& t,
                     diagnostic_updater::DiagnosticStatusWrapper* status) {
  const DiagnosticSummary summary = summarizeDiagnostics(s, t);
  status->summary(summary.level, summary.message);
  status->add("status", sht::toString(s.status));
  status->addf("confidence", "%.3f", s.confidence);
  status->add("track id", s.track_id);
  status->add("targets", s.targets.size());
  for (const TargetDiagnostic& t : s.targets) {
    char text[120];
    std::snprintf(text, sizeof(text), "%s, confidence %.3f, track %u", sht::toString(t.status),
                  t.confidence, unsigned(t.track_id));
    status->add("target " + std::to_string(t.id), text);
  }
  status->addf("seconds since last frame", "%.2f", s.seconds_since_frame);
  status->add("frames received", s.received);
  status->add("frames processed", s.processed);
  status->add("frames dropped", s.dropped);
  status->add("frames rejected", s.rejected);
  status->add("frames retracked", s.retracked);
  status->add("frames received since last report", s.received_since_report);
  status->add("frames dropped since last report", s.dropped_since_report);
  status->add("frames rejected since last report", s.rejected_since_report);
  status->add("buffered frames", s.buffer_frames);
  status->add("buffered bytes", s.buffer_bytes);
  status->add("frames evicted from the buffer by ~frame_buffer_bytes", s.buffer_evicted);
  status->add("last error", s.last_error.empty() ? "none" : s.last_error);
  status->add("last init error", s.last_init_error.empty() ? "none" : s.last_init_error);
  status->add("last remove error", s.last_remove_error.empty() ? "none" : s.last_remove_error);
}

void DiagnosticState::recordAnswer(const TrackedObjectArray& tracks, const TrackedObject* track,
                                   const std::string& frame_error) {
  std::lock_guard<std::mutex> lock(mutex_);
  const TrackedObject* any = track ? track : tracks.objects.empty() ? nullptr : &tracks.objects[0];
  if (any != nullptr) {
    processed_ = any->frames_processed;
    rejected_ = any->frames_rejected;
    retracked_ = any->frames_retracked;
  }
  if (track != nullptr) {
    status_ = sht::TrackStatus(track->status);
    confidence_ = track->status != TrackedObject::STATUS_NO_TARGET ? track->confidence : 0.0;
    track_id_ = track->track_id;
  }
  if (!tracks.retracked) targets_.clear();
  for (const TrackedObject& msg : tracks.objects) {
    TargetDiagnostic d;
    d.id = int(msg.target_id);
    d.status = sht::TrackStatus(msg.status);
    d.confidence = msg.status != TrackedObject::STATUS_NO_TARGET ? msg.confidence : 0.0;
    d.track_id = msg.track_id;
    targets_[d.id] = d;
  }
  if (!frame_error.empty()) last_error_ = frame_error;
  for (const TrackedObject& msg : tracks.objects) {
    if (!msg.error.empty()) last_error_ = msg.error;
  }
}

void DiagnosticState::removeTarget(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  targets_.erase(id);
  if (id == 1) {
    status_ = sht::TrackStatus::kNoTarget;
    confidence_ = 0.0;
  }
}

void DiagnosticState::clearTargets() {
  std::lock_guard<std::mutex> lock(mutex_);
  targets_.clear();
  status_ = sht::TrackStatus::kNoTarget;
  confidence_ = 0.0;
}

void DiagnosticState::report(DiagnosticSnapshot* s) {
  std::lock_guard<std::mutex> lock(mutex_);
  s->status = status_;
  s->confidence = confidence_;
  s->track_id = track_id_;
  s->targets.clear();
  for (const auto& t : targets_) s->targets.push_back(t.second);
  s->processed = processed_;
  s->rejected = rejected_;
  s->retracked = retracked_;
  s->last_error = last_error_;
  s->received_since_report = s->received - report_received_;
  s->dropped_since_report = s->dropped - report_dropped_;
  s->rejected_since_report = s->rejected - report_rejected_;
  report_received_ = s->received;
  report_dropped_ = s->dropped;
  report_rejected_ = s->rejected;
}

}  // namespace sht_tracker
