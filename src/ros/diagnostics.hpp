// The tracker nodelet's /diagnostics status task: what the nodelet knows at a report
// (DiagnosticSnapshot), the thresholds (DiagnosticThresholds, the ~diagnostics_* parameters),
// the level and message derived from them, and the answers' side of the state between reports
// (DiagnosticState). No node handles: unit-tested without a master.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>

#include "sht_tracker/TrackedObjectArray.h"

#include "sht_tracker/types.hpp"

namespace sht_tracker {

/// Thresholds of the status task (README, "Diagnostics").
struct DiagnosticThresholds {
  double timeout = 5.0;        ///< ~diagnostics_timeout: ERROR after this long without a frame, s
  double max_drop_rate = 0.5;  ///< ~diagnostics_max_drop_rate: WARN above this share of dropped frames
  double min_rate = 1.0;       ///< ~diagnostics_min_rate: ~track frequency below this WARNs, Hz
  double max_rate = 100.0;     ///< ~diagnostics_max_rate: ~track frequency above this WARNs, Hz
  double max_delay = 1.0;      ///< ~diagnostics_max_delay: ~track stamp older than now by more: ERROR, s

  /// One message per bad value (naming the parameter and its range); empty when all are valid.
  std::vector<std::string> validate() const;
};

/// One target at a report (the status of its last answer).
struct TargetDiagnostic {
  int id = 0;
  sht::TrackStatus status = sht::TrackStatus::kNoTarget;
  double confidence = 0.0;
  uint32_t track_id = 0;
};

/// The nodelet's state at a report. Totals are since start-up; the *_since_report counts cover
/// the frames received since the previous report.
struct DiagnosticSnapshot {
  bool any_frame = false;          ///< a frame was received since start-up
  double seconds_since_frame = 0;  ///< wall time since the last frame (since start-up if none)
  sht::TrackStatus status = sht::TrackStatus::kNoTarget;  ///< target 1's (~track's) last answer
  double confidence = 0.0;
  uint32_t track_id = 0;
  /// Every target tracked (target 1 included, in increasing id order); empty: target 1 alone
  /// or none, described by the three fields above.
  std::vector<TargetDiagnostic> targets;
  uint64_t received = 0, processed = 0, dropped = 0, rejected = 0, retracked = 0;
  uint64_t buffer_evicted = 0;     ///< frames the byte bound took out of the init buffer
  size_t buffer_frames = 0, buffer_bytes = 0;
  uint64_t received_since_report = 0, dropped_since_report = 0, rejected_since_report = 0;
  std::string last_error;          ///< last rejected frame's error (empty: none yet)
  std::string last_init_error;     ///< last rejected init's error (empty: none yet)
  std::string last_remove_error;   ///< last ~remove_target of an unknown id (empty: none yet)
};

/// Level (diagnostic_msgs::DiagnosticStatus OK / WARN / ERROR) and message of a snapshot.
/// ERROR: no frame for `timeout` seconds, or frames rejected since the last report (the message
/// carries the last error). WARN: the last frame's status low confidence or lost, or more than
/// `max_drop_rate` of the frames since the last report dropped. OK otherwise (tracking, or no
/// target while frames arrive). Every condition of the reported level is in the message. With
/// targets other than 1 in `targets`, each target's low confidence or loss is named with its id
/// and the OK message lists the ids tracked ("tracking targets 1, 2").
struct DiagnosticSummary {
  uint8_t level = 0;
  std::string message;
};
DiagnosticSummary summarizeDiagnostics(const DiagnosticSnapshot& s, const DiagnosticThresholds& t);

/// Fills a status with summarizeDiagnostics() and the snapshot's values (status, confidence,
/// counters, buffer, last errors) as key/value pairs; "targets" (their number) and one
/// "target <id>" per target ("tracking, confidence 0.830, track 1").
void fillDiagnostics(const DiagnosticSnapshot& s, const DiagnosticThresholds& t,
                     diagnostic_updater::DiagnosticStatusWrapper* status);

/// What the published answers said, for /diagnostics: written by the worker at each answer, read
/// by the diagnostics timer (a mutex of its own). The input side (frames, buffer, request
/// errors) comes from the request queue.
class DiagnosticState {
 public:
  /// An answer was published: `tracks` (every target of a first answer, or the targets tracked
  /// again), `track` (target 1's ~track, null when not published), the worker's counters.
  void recordAnswer(const TrackedObjectArray& tracks, const TrackedObject* track,
                    const std::string& frame_error);
  /// Target `id` was removed (target 1: ~track reports no target).
  void removeTarget(int id);
  /// ~stop: every target removed.
  void clearTargets();
  /// Completes `s` (its input side filled) with these values and the counts since the previous
  /// report, which this call starts anew.
  void report(DiagnosticSnapshot* s);

 private:
  std::mutex mutex_;
  uint32_t processed_ = 0, rejected_ = 0, retracked_ = 0;
  sht::TrackStatus status_ = sht::TrackStatus::kNoTarget;  // target 1's
  double confidence_ = 0.0;
  uint32_t track_id_ = 0;
  std::map<int, TargetDiagnostic> targets_;  // every target's last answer
  std::string last_error_;
  uint64_t report_received_ = 0, report_dropped_ = 0, report_rejected_ = 0;
};

}  // namespace sht_tracker
