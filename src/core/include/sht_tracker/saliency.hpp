// Top-down saliency global search (paper §III): 19 feature maps on the frame resized to
// saliency_size², weights w_S learnt by ridge regression against the box mask, distance prior
// around the last centre, binarisation and connected regions whose centres become candidates.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <opencv2/core.hpp>
#include <vector>

#include "sht_tracker/params.hpp"
#include "sht_tracker/steerable_pyramid.hpp"
#include "sht_tracker/types.hpp"

namespace sht {
namespace detail {
class WorkPool;  // src/core/work_pool.hpp
}

/// How every one of the 19 maps is normalised before the regression.
enum class MapNormalisation : int {
  kZScore = 0,  ///< zero mean, unit variance (default; a constant map becomes all zero)
  kMinMax = 1,  ///< [0, 1] (a constant map becomes all zero)
};

/// Wall-clock time (ms, steady_clock) of each step of the last computeFeatures and
/// findCandidates, for profiling the global search budget.
struct SaliencyTimings {
  double resize = 0.0;     ///< frame → side², colour conversion
  double pyramid = 0.0;    ///< steerable pyramid: forward DFT, masks, inverse DFTs
  double band_maps = 0.0;  ///< |band|, blur, resize back, normalisation of the 13 maps
  double colour = 0.0;     ///< F_R, F_G, F_B, F_Y, F_I, F_SK and their normalisation
  double weighted = 0.0;   ///< S' = F w_S and the distance prior
  double regions = 0.0;    ///< binarisation and connected regions
};

/// Saliency-guided global search. Map columns of features(), in order (paper F_FM):
/// 0 high-pass residual, 1..12 steerable subbands (scale 0 orientations 0..3, scale 1, scale 2),
/// 13 F_R, 14 F_G, 15 F_B, 16 F_Y, 17 F_I, 18 F_SK.
class SaliencySearch {
 public:
  static constexpr int kNumMaps = 19;         ///< 13 steerable subbands, R, G, B, Y, I, skin
  static constexpr int kFirstColourMap = 13;  ///< index of F_R
  static constexpr int kIntensityMap = 17;    ///< index of F_I
  static constexpr int kSkinMap = 18;         ///< index of F_SK

  /// Computes the 19 normalised maps of a frame (CV_8UC3 BGR, CV_8UC4 BGRA or CV_8UC1 grey;
  /// 16-bit is scaled to 8) resized to saliency_size × saliency_size (aspect not kept).
  /// Grey frames give all-zero colour and skin maps (F_I is the grey level). Throws
  /// std::invalid_argument, naming the value, on an empty frame or another type. `pool`
  /// (optional) runs the pyramid's bands and the 13 band maps on its threads: the same maps for
  /// any pool size.
  void computeFeatures(const cv::Mat& frame, const Params& params,
                       detail::WorkPool* pool = nullptr);

  /// Ridge regression w_S = (FᵀF + λS I)⁻¹ FᵀX_b* with X_b* = 1 inside the box of `target`
  /// (image coordinates of a frame of `frame_size`), on the maps of the last computeFeatures.
  /// The box is the warped template quadrilateral (rotation and skew included); a map pixel is
  /// inside when its centre is. Leaves the weights unchanged when there are no maps or the box
  /// covers no map pixel. Throws std::invalid_argument on a non-positive frame or template size.
  void learnWeights(const AffineState& target, int template_size, cv::Size frame_size,
                    const Params& params);
  /// The regression itself with an arbitrary target map (side² values, row-major pixels):
  /// w_S = (FᵀF + λ I)⁻¹ Fᵀ target, solved by LDLT in double precision. Throws
  /// std::invalid_argument when the target length does not match the maps or λ < 0.
  void learnWeightsFromTarget(const Eigen::VectorXf& target, double lambda);
  bool hasWeights() const { return has_weights_; }
  /// Reads `source`'s maps (its last computeFeatures) and their FᵀF instead of its own, until
  /// computeFeatures, setFeatures, reset() or a call with nullptr: the targets of one frame
  /// share one computation (MultiTracker). computeFeatures' step timings read 0 meanwhile.
  /// `source` must outlive the use.
  void borrowFeatures(const SaliencySearch* source);
  /// Forgets the weights and the last maps (a new target), keeping the pyramid's masks and the
  /// workspaces, so a re-initialisation does not rebuild them (the masks are the costly part).
  void reset();

  /// Weighted map S' = F w_S, distance prior around `last` (C = exp(−δs·Dis/maxDis)),
  /// S^c = C ⊙ S', binarisation at δb·max(S^c) (nothing when max ≤ 0), 8-connected regions of
  /// area ≥ σs; returns their centroids in image coordinates of a frame of `frame_size`,
  /// largest region first (ties: top-most first), at most max_candidates. Empty without
  /// weights or maps.
  std::vector<cv::Point2d> findCandidates(const AffineState& last, cv::Size frame_size,
                                          const Params& params);

  /// The distance prior C(p_c) = exp(−δs·Dis(p, p_c)/max_p Dis(p, p_c)) on the map grid
  /// (CV_32F; 1 at p_c, decreasing with distance, exp(−δs) at the farthest pixel).
  /// `centre` is in map pixel coordinates.
  static cv::Mat distancePrior(cv::Size map_size, cv::Point2d centre, double delta_s);

  /// Image coordinates (frame of `frame_size`) → map coordinates, and back; pixel centres are
  /// integers in both (the convention of cv::resize).
  cv::Point2d imageToMap(cv::Point2d p, cv::Size frame_size) const;
  cv::Point2d mapToImage(cv::Point2d p, cv::Size frame_size) const;

  /// Feature matrix F (side² × 19, one normalised map per column) of the last computeFeatures.
  const Eigen::MatrixXf& features() const { return maps(); }
  /// Learnt weights w_S (19).
  const Eigen::VectorXf& weights() const { return weights_; }
  /// Direct access for tests and tools: set the maps (side² × 19, used as given) and the side.
  /// Throws std::invalid_argument when the shape does not match.
  void setFeatures(const Eigen::MatrixXf& features, int side);
  /// Direct access for tests and tools: set w_S (19 values).
  void setWeights(const Eigen::VectorXf& weights);
  /// Map normalisation used by computeFeatures (default z-score, see saliency.cpp).
  void setNormalisation(MapNormalisation normalisation) { normalisation_ = normalisation; }
  MapNormalisation normalisation() const { return normalisation_; }
  /// Side of the maps (0 before the first computeFeatures / setFeatures).
  int side() const { return mapSide(); }
  /// The penalised saliency map S^c (CV_32F, side²) and its binarisation (CV_8U 0/255) of the
  /// last findCandidates.
  const cv::Mat& saliencyMap() const { return saliency_map_; }
  const cv::Mat& binaryMap() const { return binary_map_; }
  /// Computes FᵀF of these maps now (it is otherwise computed at the first regression on them),
  /// so that targets borrowing the maps may learn their weights on several threads at once.
  void prepareGram() const { gram(); }
  /// Step timings of the last computeFeatures / findCandidates.
  const SaliencyTimings& timings() const { return timings_; }

 private:
  void prepare(int side);
  // The maps read by the regression and the candidates: borrowed_'s when set.
  const Eigen::MatrixXf& maps() const { return borrowed_ ? borrowed_->features_ : features_; }
  int mapSide() const { return borrowed_ ? borrowed_->side_ : side_; }
  // FᵀF of the own maps (double), computed at the first regression on them.
  const Eigen::MatrixXd& gram() const;
  void computeColourMaps(const cv::Mat& small, bool colour);
  void computeSubbandMaps(detail::WorkPool* pool);
  void subbandMaps(int begin, int end);  // bands [begin, end) of computeSubbandMaps
  // Normalises column k of features_ (z-score or min-max, see normalisation()).
  void normaliseMap(int k);
  static void fillDistancePrior(cv::Mat* prior, cv::Point2d centre, double delta_s);
  // S^c around `centre` (map coordinates) into *saliency, its binarisation into *binary and
  // the 8-connected regions into labels_/stats_/centroids_; returns the label count (0: empty
  // map). `t` (optional) receives the weighted-map lap time.
  int labelRegions(cv::Point2d centre, const Params& params, cv::Mat* saliency, cv::Mat* binary,
                   std::chrono::steady_clock::time_point* t);

  int side_ = 0;
  const SaliencySearch* borrowed_ = nullptr;
  mutable Eigen::MatrixXd gram_;
  mutable bool gram_valid_ = false;
  MapNormalisation normalisation_ = MapNormalisation::kZScore;
  SteerablePyramid pyramid_;
  Eigen::MatrixXf features_;  // side²×19, row-major pixel order in each column
  Eigen::VectorXf weights_ = Eigen::VectorXf::Zero(kNumMaps);
  bool has_weights_ = false;
  cv::Mat saliency_map_;
  cv::Mat binary_map_;
  SaliencyTimings timings_;
  // Per-frame workspaces, reused so that a steady stream of frames does not allocate.
  cv::Mat small_, small_bgr_, grey8_, grey_;
  std::vector<cv::Mat> planes_;  // B, G, R planes of small_bgr_
  std::vector<cv::Mat> bands_;
  cv::Mat prior_, labels_, stats_, centroids_;
};

}  // namespace sht
