// Several targets in one stream: one sht::Tracker per target, and the work that does not depend
// on the target done once per frame (the frame's conversion and the 19 saliency feature maps of
// the global search). Each target keeps its own models, saliency weights, generator and status,
// so a target tracked among others gets the boxes it gets alone.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sht_tracker/params.hpp"
#include "sht_tracker/tracker.hpp"
#include "sht_tracker/types.hpp"

namespace sht {

/// One target's answer for a frame.
struct TargetResult {
  int id = 0;
  TrackResult result;
};

/// The answers of every target asked for, in increasing id order, and the frame's shared work.
struct MultiTrackResult {
  std::vector<TargetResult> targets;
  /// Wall and CPU (calling thread) milliseconds of the shared work: "frame" (conversion),
  /// "saliency_maps" (the 19 maps, when a target searches globally), both 0 with one target
  /// (it does them itself), and "total" (the whole call, every target included).
  std::map<std::string, double> shared_timings_ms;
  std::map<std::string, double> shared_cpu_timings_ms;
  /// The result of target `id` in this answer, nullptr when it was not tracked.
  const TrackResult* find(int id) const;
};

/// Any number of targets, each with an id ≥ 1 chosen by the caller.
///
/// A target's failure (a rejected init, a lost target, a frame of another size than its init
/// frame) never changes another target. Same parameters, same init calls and same frames give
/// every target the same results as a Tracker of its own.
class MultiTracker {
 public:
  explicit MultiTracker(const Params& params = Params());
  ~MultiTracker();
  // Move-only, as Tracker (declaring the moves deletes the copies); a moved-from MultiTracker
  // has no targets and the default parameters.
  MultiTracker(MultiTracker&& other);
  MultiTracker& operator=(MultiTracker&& other);

  /// Validates `params` and gives them to every target (as Tracker::setParams: values marked
  /// needs_reinit wait for the target's next init) and to the targets added later. False and
  /// *error on a bad set; nothing changes then.
  bool setParams(const Params& params, std::string* error = nullptr);
  /// The last accepted set (what a new target starts with).
  const Params& params() const;

  /// Starts target `id` on `image` at the axis-aligned box (x, y, w, h), or re-initialises it.
  /// Rejected (ok = false, error set): an id < 1, a bad box or a bad frame; a new id is then
  /// not added and an existing target tracks on as before.
  TrackResult init(int id, const cv::Mat& image, const cv::Rect2d& box);
  /// The same from an affine state.
  TrackResult init(int id, const cv::Mat& image, const AffineState& state);
  /// Removes target `id`; false when there is none.
  bool remove(int id);
  /// Removes every target.
  void clear();

  /// Tracks every target on `image`. With two or more, the frame's conversion and the saliency
  /// maps are computed once for all, and with Params::threads > 1 the targets run side by side,
  /// one thread each; a single target works exactly as a Tracker alone (its own work split
  /// over the threads). The boxes are those of one thread either way. A frame
  /// that cannot be used gives each target the answer its own Tracker would give (ok = false,
  /// the error, its last estimate).
  MultiTrackResult update(const cv::Mat& image);
  /// Tracks only the targets in `ids` (each once, in increasing order); an unknown id is
  /// answered with ok = false and an error naming it. The others are left as they are, which
  /// lets a caller track one target again over buffered frames.
  MultiTrackResult update(const cv::Mat& image, const std::vector<int>& ids);
  /// The first half of update() for the same targets (Tracker::answer): every target's
  /// estimate and status, before the models learn. `image` and the shared conversion are read
  /// until learn() has run: keep `image` alive and unchanged until then.
  MultiTrackResult answer(const cv::Mat& image);
  MultiTrackResult answer(const cv::Mat& image, const std::vector<int>& ids);
  /// The second half: every target with updates pending learns from the last answer's frame.
  /// answer(), update(), init() and setParams() run it first, so the targets get the results of
  /// update() whatever the caller does in between. `timings` (the answer's result): each
  /// target's update timings and "learn", their total, are added to its entry.
  void learn(MultiTrackResult* timings = nullptr);
  /// True between an answer() and its learn().
  bool learningPending() const;

  bool has(int id) const;
  /// The ids, increasing.
  std::vector<int> ids() const;
  size_t size() const;
  /// Target `id`'s tracker, for its state and display helpers; nullptr when there is none.
  const Tracker* target(int id) const;

 private:
  class Impl;  // src/core/multi_tracker.cpp
  std::unique_ptr<Impl> impl_;
};

}  // namespace sht
