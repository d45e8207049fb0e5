// The SHT tracker facade (paper Algorithm 2). The stages and their state live in a hidden
// implementation (src/core/tracker_impl.hpp), so this header needs only the API's types and
// code built against it need not share the core's compile flags.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sht_tracker/params.hpp"
#include "sht_tracker/types.hpp"

namespace sht {

/// Saliency-guided hierarchical tracker.
///
/// Input frames are CV_8UC1 (grey), CV_8UC3 (BGR) or CV_8UC4 (BGRA); CV_16U frames are scaled
/// to 8 bits. Anything else, an empty frame or a frame whose size differs from the init frame
/// is rejected: the result has ok = false and an error naming the value and the limit. A size
/// change also stops tracking (status kNoTarget) since the box no longer refers to the image.
///
/// Same parameters (including seed) and same frames give the same results.
class Tracker {
 public:
  explicit Tracker(const Params& params = Params());
  ~Tracker();
  // Not copyable: the stages' OpenCV matrices would share their buffers. A moved-from tracker
  // is a fresh one with the default parameters, not tracking.
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;
  Tracker(Tracker&& other);
  Tracker& operator=(Tracker&& other);

  /// Replaces the parameters after validating them (false and *error on a bad set, the old set
  /// stays). Values marked needs_reinit in paramTable() take effect at the next init.
  bool setParams(const Params& params, std::string* error = nullptr);
  /// Parameters in force now (those awaiting a re-init are in pendingParams()).
  const Params& params() const;
  const Params& pendingParams() const;

  /// Starts tracking the axis-aligned box (x, y, w, h; 0-based top-left) in `image`.
  TrackResult init(const cv::Mat& image, const cv::Rect2d& box);
  /// Starts tracking from an affine state (a rotated or skewed quadrilateral).
  TrackResult init(const cv::Mat& image, const AffineState& state);
  /// Tracks one frame: answer() then learn(), in one call.
  TrackResult update(const cv::Mat& image);
  /// The first half of update(): the frame's estimate and status, final (state() moves to
  /// them), before the models learn from the frame. A caller that must answer quickly (a node)
  /// publishes this, then calls learn(), perhaps on another thread while the next frame
  /// arrives. `image`'s pixels are read until the updates have run: keep it alive and
  /// unchanged until then. The result's timings cover this half only.
  TrackResult answer(const cv::Mat& image);
  /// The second half: the models learn from the last answer's frame (nothing when none is
  /// pending). Every call that changes the models (answer, update, init, setParams) runs it
  /// first, so answer() and learn() give the results of update() whatever the caller does in
  /// between; stop() drops them (the next init trains every model afresh). The const readers
  /// (confidenceAt, superpixelImage, histogramTemplate) never run it: between answer() and
  /// learn() they read the models as that answer used them. Not thread-safe, as every call here: a caller
  /// that runs it on another thread makes no other call until it returns. `timings`: the
  /// updates' stage timings and "learn", their total, are added to it.
  void learn(TrackResult* timings = nullptr);
  /// True between an answer() and its learn().
  bool learningPending() const;
  /// Stops tracking; update() then returns status kNoTarget until the next init.
  void stop();

  /// Diagnostic: the L2-RLS confidence the current appearance model gives `state` on `image`
  /// (the value the integration compares with τc, τcw and τ̄c, and the status thresholds with
  /// the estimate's), without changing anything in the tracker. Called before update(image),
  /// it tells whether a box (the ground truth, say) would have been preferred by the model the
  /// search used (after answer(), before learn(): the model that answer used). NaN, with
  /// *error set, when not tracking or the image or state is not valid.
  double confidenceAt(const cv::Mat& image, const AffineState& state,
                      std::string* error = nullptr) const;
  /// The same for an axis-aligned box (x, y, w, h; 0-based top-left) at the template's shape.
  double confidenceAt(const cv::Mat& image, const cv::Rect2d& box,
                      std::string* error = nullptr) const;

  bool tracking() const;
  const AffineState& state() const;
  cv::Size frameSize() const;

  /// Display helpers for the last frame (empty until computed): the saliency map S and its
  /// binary map (global search), the last superpixel segmentation, and the HSV histogram
  /// template H_t of the superpixel stage (a copy: H, S and V bins concatenated; empty without
  /// the stage; with an update pending, the template before it). No Eigen type crosses this API, so callers need not share the core's flags.
  const cv::Mat& saliencyMap() const;
  const cv::Mat& binarySaliencyMap() const;
  const cv::Mat& superpixelImage() const;
  std::vector<float> histogramTemplate() const;

 private:
  friend class MultiTracker;  // passes the frame's shared work to Impl::update
  class Impl;                 // src/core/tracker_impl.hpp
  std::unique_ptr<Impl> impl_;
};

/// Pays once, now, what the first init in a process would pay (OpenCV builds its Lab colour
/// tables on first use, about 150 ms here, and sets up its DFT, HOG and SLIC code): a tracker
/// with the default parameters runs an init and two frames on a small synthetic image, and its
/// results are discarded. A node calls it at start-up so that its first frame is answered as
/// quickly as the others. Thread-safe; true for the call that did the work, false after.
bool warmUp();

}  // namespace sht
