// Top-down saliency global search (paper §III): 19 feature maps on the frame resized to
// saliency_size², weights w_S learnt by ridge regression against the box mask, distance prior
// around the last centre, binarisation and connected regions whose centres become candidates.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sht_tracker/params.hpp"
#include "sht_tracker/steerable_pyramid.hpp"
#include "sht_tracker/types.hpp"

namespace sht {

class SaliencySearch {
 public:
  static constexpr int kNumMaps = 19;  ///< 13 steerable subbands, R, G, B, Y, I, skin

  /// Computes the 19 normalised maps of a frame (CV_8UC3 BGR or CV_8UC1 grey) resized to
  /// saliency_size × saliency_size. Grey frames give all-zero colour and skin maps.
  void computeFeatures(const cv::Mat& frame, const Params& params);

  /// Ridge regression w_S = (FᵀF + λS I)⁻¹ FᵀX_b* with X_b* = 1 inside the box of `target`
  /// (image coordinates of a frame of `frame_size`), on the maps of the last computeFeatures.
  void learnWeights(const AffineState& target, int template_size, cv::Size frame_size,
                    const Params& params);
  bool hasWeights() const { return has_weights_; }

  /// Weighted map S', distance prior around `last` (exp(−δs·Dis/maxDis)), binarisation at
  /// δb·max, 8-connected regions of area ≥ σs; returns their centres in image coordinates,
  /// largest region first, at most max_candidates.
  std::vector<cv::Point2d> findCandidates(const AffineState& last, cv::Size frame_size,
                                          const Params& params);

  /// The distance prior C(p_c) on the map grid (1 at p_c, decreasing with distance).
  static cv::Mat distancePrior(cv::Size map_size, cv::Point2d centre, double delta_s);

  /// Feature matrix F (pixels × 19) of the last computeFeatures.
  const Eigen::MatrixXf& features() const { return features_; }
  /// Learnt weights w_S (19).
  const Eigen::VectorXf& weights() const { return weights_; }
  /// Direct access for tests and tools: set the maps (pixels × 19) and the map side.
  void setFeatures(const Eigen::MatrixXf& features, int side);
  /// The penalised saliency map S^c (CV_32F, side²) and its binarisation (CV_8U 0/255) of the
  /// last findCandidates.
  const cv::Mat& saliencyMap() const { return saliency_map_; }
  const cv::Mat& binaryMap() const { return binary_map_; }

 private:
  int side_ = 0;
  SteerablePyramid pyramid_;
  Eigen::MatrixXf features_;  // side²×19, row-major pixel order
  Eigen::VectorXf weights_ = Eigen::VectorXf::Zero(kNumMaps);
  bool has_weights_ = false;
  cv::Mat saliency_map_;
  cv::Mat binary_map_;
};

}  // namespace sht
