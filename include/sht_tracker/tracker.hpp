// The SHT tracker facade (paper Algorithm 2): owns the stages and runs them on each frame.
#pragma once

#include <random>
#include <string>

#include <opencv2/core.hpp>

#include "sht_tracker/l2rls.hpp"
#include "sht_tracker/params.hpp"
#include "sht_tracker/saliency.hpp"
#include "sht_tracker/scale_filter.hpp"
#include "sht_tracker/superpixel_matching.hpp"
#include "sht_tracker/translation_filter.hpp"
#include "sht_tracker/types.hpp"

namespace sht {
namespace detail {
// An accepted frame as the stages use it (tracker.cpp, convertFrame). grey8 and bgr may be views
// of the caller's image (no copy); the flags say so, so that the next frame's conversion does
// not write into the caller's buffer.
struct ConvertedFrame {
  cv::Mat grey;   // CV_32FC1 in [0, 1]
  cv::Mat grey8;  // CV_8UC1
  cv::Mat bgr;    // CV_8UC3
  bool colour = false;
  bool grey8_is_view = false;
  bool bgr_is_view = false;
};
}  // namespace detail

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

  /// Replaces the parameters after validating them (false and *error on a bad set, the old set
  /// stays). Values marked needs_reinit in paramTable() take effect at the next init.
  bool setParams(const Params& params, std::string* error = nullptr);
  /// Parameters in force now (those awaiting a re-init are in pendingParams()).
  const Params& params() const { return active_; }
  const Params& pendingParams() const { return pending_; }

  /// Starts tracking the axis-aligned box (x, y, w, h; 0-based top-left) in `image`.
  TrackResult init(const cv::Mat& image, const cv::Rect2d& box);
  /// Starts tracking from an affine state (a rotated or skewed quadrilateral).
  TrackResult init(const cv::Mat& image, const AffineState& state);
  /// Tracks one frame.
  TrackResult update(const cv::Mat& image);
  /// Stops tracking; update() then returns status kNoTarget until the next init.
  void stop();

  /// Diagnostic: the L2-RLS confidence the current appearance model gives `state` on `image`
  /// (the value the integration compares with τc, τcw and τ̄c, and the status thresholds with
  /// the estimate's), without changing anything in the tracker. Called before update(image),
  /// it tells whether a box (the ground truth, say) would have been preferred by the model the
  /// search used. NaN, with *error set, when not tracking or the image or state is not valid.
  double confidenceAt(const cv::Mat& image, const AffineState& state,
                      std::string* error = nullptr) const;
  /// The same for an axis-aligned box (x, y, w, h; 0-based top-left) at the template's shape.
  double confidenceAt(const cv::Mat& image, const cv::Rect2d& box,
                      std::string* error = nullptr) const;

  bool tracking() const { return initialised_; }
  const AffineState& state() const { return state_; }
  cv::Size frameSize() const { return frame_size_; }

  /// Display helpers for the last frame (empty until computed).
  const cv::Mat& saliencyMap() const { return saliency_.saliencyMap(); }
  const cv::Mat& binarySaliencyMap() const { return saliency_.binaryMap(); }
  const cv::Mat& superpixelImage() const { return matcher_.lastSegmentation(); }
  const SaliencySearch& saliency() const { return saliency_; }
  const SuperpixelMatcher& superpixelMatcher() const { return matcher_; }
  const L2RlsModel& appearance() const { return model_; }

 private:
  // Converts an accepted frame into frame_ (grey float [0,1], grey and BGR 8-bit); false + error.
  bool prepareFrame(const cv::Mat& image, std::string* error);
  // Runs the translation filter around the last estimate (use_translation_filter): its
  // response then scores the local search's particles; false when it gave none.
  bool detectTranslation(TrackResult* result);
  // translation_filter_weight · (1 − r) for the filter's relative response r at the state's
  // centre, clamped to [−1, 1]; 0 without a response this frame.
  double translationCost(const AffineState& s) const;
  // Trains the scale or aspect filter from scratch at `at` on the current frame.
  void initShapeFilter(ScaleFilter* filter, const AffineState& at);
  // Clamps a state to the frame so that a drifting estimate stays a valid warp.
  AffineState clampToFrame(const AffineState& s) const;
  // Global search and integration mechanism (paper §III-IV, src/core/global_search.cpp): fills
  // the result's candidates, θ* and search case; moves *centre to the best candidate (case 2)
  // or sets *skip_local with *best_candidate as the estimate (case 1). *candidate_mirrored: the
  // best candidate's orientation (use_mirror; mirrored_ otherwise).
  void globalSearch(TrackResult* result, AffineState* centre, AffineState* best_candidate,
                    double* theta_star, bool* skip_local, bool* candidate_mirrored);
  // Local search (paper §V) around `centre`; fills best-histogram for the H_t update. With
  // `also_around` (not null), the share `share` of the particles is drawn around that state
  // instead (the last estimate when the search is centred on a saliency candidate, or the last
  // confident estimate after an unconfident frame). The particles around `centre` are scored
  // in the orientation `centre_mirrored`, those around `also_around` in mirrored_;
  // *estimate_mirrored receives the orientation of the particle the estimate comes from.
  AffineState localSearch(const AffineState& centre, bool centre_mirrored, TrackResult* result,
                          Eigen::VectorXf* best_histogram, bool* estimate_mirrored,
                          const AffineState* also_around = nullptr, double share = 0.0);
  // samplePatches on the current frame, each patch flipped left-right when `mirrored`.
  void orientedPatches(const std::vector<AffineState>& states, bool mirrored,
                       Eigen::MatrixXf* patches, cv::Mat* map_buffer = nullptr) const;
  void fillResult(const AffineState& estimate, TrackResult* result) const;

  Params active_;
  Params pending_;
  std::mt19937_64 rng_;
  L2RlsModel model_;
  SaliencySearch saliency_;
  SuperpixelMatcher matcher_;
  ScaleFilter scale_filter_;  // use_scale_filter (scale_filter.hpp)
  ScaleFilter aspect_filter_{ScaleFilter::Axis::kAspect};  // use_aspect_filter
  TranslationFilter translation_filter_;  // use_translation_filter
  TranslationResponse candidate_response_;  // the filter at a candidate it preferred, this frame
  bool translation_sure_ = false;  // this frame's filter peak steers the search (min_psr)
  bool initialised_ = false;
  AffineState state_;
  cv::Size frame_size_;
  TrackStatus last_status_ = TrackStatus::kNoTarget;      // from the L2-RLS confidence alone
  TrackStatus reported_status_ = TrackStatus::kNoTarget;  // with the filter's PSR as well
  AffineState last_confident_;     // the last estimate with status tracking (recovery_share)
  int frames_since_confident_ = 0; // frames since last_confident_
  // The current frame as grey float [0, 1], grey 8-bit and BGR 8-bit; its buffers are reused
  // from frame to frame (prepareFrame).
  detail::ConvertedFrame frame_;
  // The model's orientation: true once the target matched it flipped (use_mirror); every patch
  // is then flipped before it is scored or learnt.
  bool mirrored_ = false;
  cv::Mat map_buffer_;        // sampling grid, reused every frame
  Eigen::MatrixXf patches_;   // the particles' patches, reused every frame
};

}  // namespace sht
