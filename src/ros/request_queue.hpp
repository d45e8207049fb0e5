// The nodelet's inputs, between the subscription callbacks and the worker: the waiting slot (the
// latest frame), the buffer of recent frames that stamped inits start on, the pending requests
// (an init per target, removals, ~stop, a parameter change) and the request errors reported with
// the next first answer. One mutex guards them all; no node handles, so it is unit-tested
// without a master.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <geometry_msgs/Polygon.h>
#include <ros/time.h>
#include <sensor_msgs/RegionOfInterest.h>

#include "diagnostics.hpp"
#include "frame_buffer.hpp"
#include "sht_tracker/params.hpp"

namespace sht_tracker {

/// An init request as received; decoded against the template size in force at init time.
struct InitRequest {
  int id = 1;       ///< the target (~init, ~init_roi and ~init_box: 1)
  ros::Time stamp;  ///< zero: the next frame
  bool from_roi = false;
  geometry_msgs::Polygon polygon;
  sensor_msgs::RegionOfInterest roi;
};

/// A rejected init, reported with the next first answer. `id` as received (0 or beyond int for
/// an invalid one).
struct TargetError {
  uint32_t id = 0;
  std::string text;
};

/// The input side's counters that every TrackedObject carries.
struct InputCounters {
  uint32_t received = 0;
  uint32_t dropped = 0;  ///< frames replaced in the slot before they were processed
  uint32_t evicted = 0;  ///< frames the byte bound took out of the buffer
};

/// What a push did to the buffer (for the nodelet's throttled warning).
struct PushResult {
  size_t evicted = 0;  ///< frames dropped by the byte bound for this push
  size_t kept = 0, bytes = 0, max_bytes = 0;
  uint64_t evicted_total = 0;
};

/// The worker's next job (RequestQueue::next), in this priority: quit, a parameter change, ~stop,
/// removals, a stamped init whose frame is buffered (a catch-up), the frame in the slot.
struct Work {
  enum class Kind { kQuit, kParams, kStop, kRemoves, kCatchUp, kFrame };
  Kind kind = Kind::kQuit;
  sht::Params params;           ///< kParams: the set to apply
  std::map<int, bool> removes;  ///< kRemoves: id -> the removal cancelled a pending init
  /// kCatchUp: the inits stamped with frames[0] (one per target); kFrame: every pending init,
  /// due on this frame.
  std::vector<InitRequest> inits;
  /// kCatchUp: the buffered frames from the inits' frame to the newest; kFrame: the slot's frame.
  std::vector<BufferedFrame> frames;
  /// kCatchUp: the index of the frame waiting in the slot if it is among `frames`, else 0. The
  /// frame stays in the slot until the catch-up reaches it (takeSlot), so that it is tracked as
  /// usual should the init fail.
  uint64_t slot_index = 0;
  std::vector<std::string> warnings;  ///< kCatchUp: an init older than every buffered frame
};

class RequestQueue {
 public:
  RequestQueue() = default;
  RequestQueue(const RequestQueue&) = delete;
  RequestQueue& operator=(const RequestQueue&) = delete;

  /// The buffer's bounds (frames, message bytes); set before the first frame.
  void configureBuffer(size_t frames, size_t bytes);
  /// Opens the queue: next() waits for work from now on; `now` starts the no-frame timeout.
  void start(ros::WallTime now);
  /// Closes it: next() returns kQuit from now on.
  void shutdown();

  // ---- the callbacks' side ----
  /// Stores a frame in the slot and the buffer, numbered in arrival order. A frame still waiting
  /// in the slot is replaced and counts as dropped.
  PushResult push(BufferedFrame frame, ros::WallTime now);
  /// A newer init of the same target replaces one not applied yet.
  void requestInit(const InitRequest& request);
  /// Removes target `id` between frames; an init of it not applied yet goes too (requests apply
  /// in the order received).
  void requestRemove(int id);
  /// Every target goes, and every request not applied yet.
  void requestStop();
  void setParams(const sht::Params& params);
  sht::Params params() const;
  /// The parameters in force at start-up, clearing the change flag (the worker is not running).
  sht::Params takeParams();
  /// A rejected init, reported with the next first answer and in /diagnostics.
  void addInitError(uint32_t id, const std::string& text);
  /// The last init error in /diagnostics only (the answer at hand reports it).
  void noteInitError(int id, const std::string& text);
  void addRemoveError(const std::string& text);

  // ---- the worker's side ----
  /// Waits for the next job.
  Work next();
  /// The slot holds frame `index`: takes it out (the catch-up gives it its first answer), true.
  bool takeSlot(uint64_t index);
  /// After a catch-up: `consumed` false (the init's frame could not be read) puts the inits back
  /// for the next frame unless a newer one came; `caught_up` marks the frames done.
  void finishCatchUp(const Work& work, bool consumed, bool caught_up);
  /// After the slot's frame: `consumed` false puts its inits back (a newer one wins).
  void finishFrame(const Work& work, bool consumed);
  /// The request errors since the last first answer, for the next one (and cleared).
  void takeReportErrors(std::vector<TargetError>* init_errors, std::string* remove_error);
  InputCounters counters() const;
  /// The input side of a /diagnostics report: frames, buffer and last request errors.
  void fillSnapshot(ros::WallTime now, DiagnosticSnapshot* s) const;

 private:
  bool hasWork() const;          // under mutex_
  int dueBufferedInit() const;   // a pending init whose frame is buffered (or older): its id
  void takeCatchUp(Work* work);  // under mutex_, dueBufferedInit() != 0

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool running_ = false;
  FrameBuffer buffer_;
  std::optional<BufferedFrame> latest_;        // the single waiting slot
  std::map<int, InitRequest> pending_inits_;   // one per target
  std::map<int, bool> pending_removes_;        // id -> the removal cancelled a pending init
  std::vector<TargetError> pending_init_errors_;
  std::string pending_remove_error_;
  bool stop_requested_ = false;
  sht::Params params_;
  bool params_changed_ = false;
  uint64_t next_index_ = 1, last_processed_index_ = 0;
  uint32_t received_ = 0, dropped_ = 0;
  ros::WallTime start_time_, last_arrival_;
  bool any_frame_ = false;
  std::string last_init_error_, last_remove_error_;
};

}  // namespace sht_tracker
