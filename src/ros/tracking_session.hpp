// The nodelet's tracking: the sht::MultiTracker, the targets' track ids and last statuses, the
// frame counters, and the model updates run after each answer (on a thread of their own with
// threads >= 2). track() turns one frame and the inits due on it into a FrameOutcome, from which
// the messages are built (messages.hpp). Logs through rosconsole under the nodelet's name; no
// node handles, so it is unit-tested without a master.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "background_task.hpp"
#include "frame_buffer.hpp"
#include "request_queue.hpp"
#include "sht_tracker/multi_tracker.hpp"

namespace sht_tracker {

/// One target's answer for a frame.
struct TargetAnswer {
  int id = 0;
  sht::TrackResult result;
  bool updated = false;     ///< update() ran for it on this frame (its debug maps belong to it)
  bool init_frame = false;  ///< initialised on this frame
  std::string error;        ///< why the frame was rejected for it (empty: tracked)
  uint32_t track_id = 0;    ///< its inits so far
  cv::Size frame_size;      ///< the frame's, else the last one the target saw
};

/// Everything the messages of one tracked frame are made of.
struct FrameOutcome {
  /// true: a first answer (every target; ~track and ~tracks); false: a stamped init's catch-up
  /// tracked the targets `retracked` again on a frame answered or dropped before.
  bool first = true;
  std::vector<int> retracked;
  std::vector<TargetAnswer> answers;  ///< in increasing id
  std::string frame_error;            ///< the frame could not be read (every target's error)
  std::vector<TargetError> init_errors;  ///< reported with this answer
  std::string remove_error;
  TargetAnswer target1;  ///< target 1 without an answer here: its track id and frame size
  uint32_t frames_processed = 0, frames_rejected = 0, frames_retracked = 0;
  cv::Mat image;           ///< the decoded frame (empty when unreadable)
  ros::WallTime start;     ///< when the worker took the frame
  bool inits_consumed = false;  ///< the frame could be read, the inits were tried
};

class TrackingSession {
 public:
  TrackingSession() = default;
  ~TrackingSession();  // waits for the model updates
  TrackingSession(const TrackingSession&) = delete;
  TrackingSession& operator=(const TrackingSession&) = delete;

  /// The rosconsole name its messages go under (the nodelet's).
  void setLogName(const std::string& name) { log_name_ = name; }

  /// Waits for the model updates, then sets the parameters (false and *error when rejected).
  bool setParams(const sht::Params& params, std::string* error);
  /// ~stop: every target goes.
  void clear();
  /// Removes target `id`; false when there is none.
  bool remove(int id);
  std::vector<int> ids() const { return tracker_.ids(); }
  const sht::Params& params() const { return tracker_.params(); }
  /// The tracker of target `id` (null: none). Between track() and startLearning() only.
  const sht::Tracker* target(int id) const { return tracker_.target(id); }

  /// Tracks one frame after applying `inits` on it. `retrack` null: a first answer (every
  /// target), which reports the request errors waiting in `requests`; else only the targets
  /// *retrack are tracked again (a catch-up). A rejected init is reported with this answer, or,
  /// on a catch-up, takes its target out of *retrack and waits in `requests` for the next first
  /// answer; when no target is left, or the frame of a catch-up's inits cannot be read, the
  /// result is false and nothing is to be published. `histogram_of`: the target whose colour
  /// template is read into *histogram before the answer (no update pending then), 0: none.
  bool track(const BufferedFrame& frame, const std::vector<InitRequest>& inits,
             std::vector<int>* retrack, RequestQueue* requests, FrameOutcome* out,
             int histogram_of = 0, std::vector<float>* histogram = nullptr);
  /// The model updates of the answer just published (sht::MultiTracker::learn): with threads
  /// >= 2 on the learning thread, beside the next frame's arrival and decoding; with one thread
  /// here, now. `frame` and `image` are kept until they have run (the core reads the pixels).
  void startLearning(const BufferedFrame& frame, const cv::Mat& image);
  /// Waits for those updates; every use of the tracker comes after it.
  void finishLearning();

 private:
  void applyInits(const BufferedFrame& frame, const cv::Mat& image,
                  const std::vector<InitRequest>& inits, std::vector<int>* retrack,
                  RequestQueue* requests, FrameOutcome* out, std::map<int, TargetAnswer>* answers);
  void updateTargets(const cv::Mat& image, const std::vector<int>& ids,
                     std::map<int, TargetAnswer>* answers);
  sht::TrackResult lastEstimate(int id) const;
  void collect(std::map<int, TargetAnswer>* answers, FrameOutcome* out);

  std::string log_name_;
  sht::MultiTracker tracker_;
  std::map<int, sht::TrackStatus> last_status_;  // per target, its last answer's
  std::map<int, uint32_t> track_ids_;  // per target, its inits so far (kept after a removal)
  // The updates' wall ms per target, written by the learning task, reported with the target's
  // next answer (stage "previous_learn").
  std::map<int, double> learn_ms_;
  uint32_t frames_processed_ = 0, frames_rejected_ = 0, frames_retracked_ = 0;
  BackgroundTask learner_;  // last: it stops before the tracker and the buffers it reads go
};

}  // namespace sht_tracker
