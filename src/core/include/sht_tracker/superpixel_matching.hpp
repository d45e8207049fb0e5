// Superpixel HSV histogram matching (paper §V-A): SLIC superpixels (cv::ximgproc) of each
// candidate patch, mean HSV per superpixel, 5-bin soft histograms per channel, cosine similarity
// against the template H_t, error e_h = 1/(k_h + L_h), and the template update with γ.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/ximgproc/slic.hpp>

#include "sht_tracker/params.hpp"
#include "sht_tracker/types.hpp"

namespace sht {
namespace detail {
class WorkPool;  // src/core/work_pool.hpp
}

constexpr int kHistogramBins = 5;                     ///< bins per channel, centres 0.1..0.9
constexpr int kHistogramLength = 3 * kHistogramBins;  ///< H, S, V concatenated

/// Hue is an angle: red sits at both ends of [0, 1]. The paper measures the hue distance to a
/// bin centre linearly; this package measures it around the circle (min(|h−c|, 1−|h−c|)) so
/// that the two halves of a red target fall in the same bins (docs/STAGE_NOTES.md, "Circular
/// hue").
constexpr bool kCircularHue = true;

/// Soft histogram of eq. (hisbin): H_oj = Σ_i exp(−k_o (s_oi − c_oj)²) per channel o of the
/// superpixels' mean HSV values (each in [0, 1]), bin centres c_oj = 0.1, 0.3, .., 0.9,
/// concatenated H|S|V (kHistogramLength values). With `circular_hue` the hue difference is
/// taken around the circle; false gives the paper's linear distance. `weights` (same length as
/// the colours, else ignored) scales each superpixel's term: H_oj = Σ_i w_i exp(..) (kUnion uses
/// it for superpixels clipped by a box). Non-finite colours and weights ≤ 0 are skipped; an
/// empty list gives zeros.
Eigen::VectorXf softHsvHistogram(const std::vector<cv::Vec3f>& superpixel_hsv, double k_o,
                                 bool circular_hue = kCircularHue,
                                 const std::vector<float>* weights = nullptr);

/// Cosine similarity L_h = ⟨a, b⟩/(‖a‖‖b‖); 0 when either is zero, non-finite or the sizes differ.
double cosineSimilarity(const Eigen::VectorXf& a, const Eigen::VectorXf& b);

/// e_h = 1/(k_h + L_h). k_h > 0 (params validation) keeps it finite for L_h ∈ [0, 1].
double histogramError(double similarity, double k_h);

/// SLIC region size (superpixel side in pixels) that gives about `num_superpixels` regions on a
/// `side`×`side` patch: round(sqrt(side²/N_h)), at least 2.
int slicRegionSize(int side, int num_superpixels);

/// Scores candidate states by the colour distribution of their superpixels (paper §V-A).
/// Two segmentation variants (Params::superpixel_mode):
///  - kPerPatch: SLIC on each candidate's warped colour patch (superpixel_patch_size side), as
///    the paper does;
///  - kUnion: SLIC once on the bounding rectangle of all candidate boxes, resized so that a
///    candidate box spans about superpixel_patch_size pixels; each candidate then takes the
///    parts of the superpixels that fall inside its (rotation-free) box, each weighted by its
///    pixel count there relative to a nominal superpixel (capped at 1).
/// SLIC runs on the CIELAB image (OpenCV's recommendation); the colour of a superpixel is the
/// mean BGR of its pixels converted to HSV, which avoids averaging the circular hue. The cue
/// separates target from background well but ranks candidates a few pixels apart only weakly
/// (docs/STAGE_NOTES.md, "The superpixel cue's quality").
class SuperpixelMatcher {
 public:
  /// Starts H_t from the target patch of the first frame (CV_8UC3 BGR). A bad image or state
  /// leaves the matcher uninitialised.
  void init(const cv::Mat& bgr, const AffineState& target, const Params& params);
  bool initialised() const { return template_.size() == kHistogramLength; }

  /// Histograms (kHistogramLength × N) and errors e_h (N) of the candidate states. Before init,
  /// or on a bad image (empty / not CV_8UC3), every histogram is zero and every error is
  /// 1/k_h, so the histogram cue is neutral.
  /// `pool` (optional; kPerPatch only) segments chunks of candidates on its threads: the same
  /// values for any pool size.
  void score(const cv::Mat& bgr, const std::vector<AffineState>& states, const Params& params,
             Eigen::MatrixXf* histograms, Eigen::VectorXf* errors,
             detail::WorkPool* pool = nullptr);

  /// H_t ← γ H_t + (1 − γ) ((1 − ρ) H* + ρ H_1) (eq. htupdate, γ = template_rate, with the
  /// first histogram H_1 mixed in at ρ = template_anchor; ρ = 0 is the paper's update). Ignores
  /// a histogram of the wrong size or with non-finite values.
  void updateTemplate(const Eigen::VectorXf& best, const Params& params);

  const Eigen::VectorXf& histogramTemplate() const { return template_; }
  /// H_1, the histogram init() started H_t from.
  const Eigen::VectorXf& initialTemplate() const { return initial_; }
  /// Superpixel segmentation of the best-scored patch (highest L_h) of the last score() call,
  /// drawn as a CV_8UC3 image with the SLIC contours (getLabelContourMask) in yellow, enlarged
  /// by an integer factor (nearest neighbour) to at least 96 pixels a side, for display.
  /// Empty before the first score().
  const cv::Mat& lastSegmentation() const { return last_segmentation_; }

  /// Mean HSV (each in [0,1]) of each SLIC superpixel of a BGR patch (CV_8UC3), segmented with
  /// slicRegionSize(min(rows, cols), num_superpixels) and slic_iterations. `labels`, when given,
  /// receives the CV_32S label image. An empty or non-CV_8UC3 patch gives an empty list.
  static std::vector<cv::Vec3f> superpixelColours(const cv::Mat& bgr_patch, const Params& params,
                                                  cv::Mat* labels = nullptr);

 private:
  struct SlicScratch;
  void scorePerPatch(const cv::Mat& bgr, const std::vector<AffineState>& states,
                     const Params& params, Eigen::MatrixXf* histograms, detail::WorkPool* pool);
  /// SLIC (OpenCV's algorithm and arithmetic) of a CV_8UC3 Lab image into `labels` (CV_32S, the
  /// given size) with the buffers of `scratch`; returns the number of superpixels. Only where
  /// slicMatchesOpenCv() holds.
  static int slicLabels(const cv::Mat& lab, int region, float ruler, int iterations,
                        cv::Mat* labels, SlicScratch* scratch);
  // Every patch's superpixel colours (BGR in [0, 1]), patch after patch: patch k's are
  // colours[first[k]] up to colours[first[k + 1]].
  struct PatchColours {
    std::vector<cv::Vec3f> colours;
    std::vector<int> first;
  };
  PatchColours segmentPatches(const std::vector<bool>& valid, int side, const Params& params,
                              int parts, detail::WorkPool* pool);
  static int segmentPatch(const cv::Mat& lab, int region, int iterations, bool by_hand,
                          cv::Mat* labels, SlicScratch* scratch);
  void scoreUnion(const cv::Mat& bgr, const std::vector<AffineState>& states, const Params& params,
                  Eigen::MatrixXf* histograms);

  Eigen::VectorXf template_;
  Eigen::VectorXf initial_;  // H_1
  cv::Mat last_segmentation_;
  // Per-call buffers kept to avoid reallocation (OpenCV's SLIC objects cannot be reused: each is
  // bound to its image at construction, so kPerPatch runs slicLabels on these buffers instead).
  cv::Mat stack_, lab_, labels_;
  struct SlicScratch {
    std::vector<int> edge;
    std::vector<float> seeds, dist;
    std::vector<double> sums;
  } slic_scratch_;
  std::vector<SlicScratch> part_scratch_;  // score() with a pool: parts 1, 2, ...
  std::vector<cv::Ptr<cv::ximgproc::SuperpixelSLIC>> slic_;  // kUnion's one SLIC object
  std::vector<cv::Rect> union_rects_;                        // candidate boxes, union coords
};

/// Joint likelihood of eq. (condce) with the ideal point e* = component-wise minimum:
/// p = exp(−μ1 (e1−e1*)/(max e1−e1*) − μ2 (e2−e2*)/(max e2−e2*)), μ2 = 1 − μ1 (μ1 clamped to
/// [0, 1]); a zero range contributes 0. Minimum and maximum are taken over the finite entries;
/// a non-finite entry counts as the worst value of its component (normalised error 1). Sizes
/// that differ: e2 is ignored (μ2 term 0). The result is finite and in (0, 1].
Eigen::VectorXf jointLikelihood(const Eigen::VectorXf& e1, const Eigen::VectorXf& e2, double mu1);

}  // namespace sht
