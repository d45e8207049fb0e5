// Superpixel HSV histogram matching (paper §V-A): SLIC superpixels (cv::ximgproc) of each
// candidate patch, mean HSV per superpixel, 5-bin soft histograms per channel, cosine similarity
// against the template H_t, error e_h = 1/(k_h + L_h), and the template update with γ.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sht_tracker/params.hpp"
#include "sht_tracker/types.hpp"

namespace sht {

constexpr int kHistogramBins = 5;                     ///< bins per channel, centres 0.1..0.9
constexpr int kHistogramLength = 3 * kHistogramBins;  ///< H, S, V concatenated

/// Soft histogram of eq. (hisbin): H_oj = Σ_i exp(−k_o (s_oi − c_oj)²) per channel o of the
/// superpixels' mean HSV values (each in [0, 1]), concatenated H|S|V.
Eigen::VectorXf softHsvHistogram(const std::vector<cv::Vec3f>& superpixel_hsv, double k_o);

/// Cosine similarity ⟨a, b⟩/(‖a‖‖b‖); 0 when either is zero.
double cosineSimilarity(const Eigen::VectorXf& a, const Eigen::VectorXf& b);

/// e_h = 1/(k_h + L_h).
double histogramError(double similarity, double k_h);

class SuperpixelMatcher {
 public:
  /// Starts H_t from the target patch of the first frame (CV_8UC3 BGR).
  void init(const cv::Mat& bgr, const AffineState& target, const Params& params);
  bool initialised() const { return template_.size() == kHistogramLength; }

  /// Histograms (kHistogramLength × N) and errors e_h (N) of the candidate states.
  void score(const cv::Mat& bgr, const std::vector<AffineState>& states, const Params& params,
             Eigen::MatrixXf* histograms, Eigen::VectorXf* errors);

  /// H_t ← γ H_t + (1 − γ) H*.
  void updateTemplate(const Eigen::VectorXf& best, const Params& params);

  const Eigen::VectorXf& histogramTemplate() const { return template_; }
  /// Superpixel segmentation of the best-scored patch of the last score() call, drawn as a
  /// CV_8UC3 image with contours (for display).
  const cv::Mat& lastSegmentation() const { return last_segmentation_; }

  /// Mean HSV (each in [0,1]) of each SLIC superpixel of a BGR patch.
  static std::vector<cv::Vec3f> superpixelColours(const cv::Mat& bgr_patch, const Params& params,
                                                  cv::Mat* labels = nullptr);

 private:
  Eigen::VectorXf template_;
  cv::Mat last_segmentation_;
};

/// Joint likelihood of eq. (condce) with the ideal point e* = component-wise minimum:
/// p ∝ exp(−μ1 (e1−e1*)/(max e1−e1*) − μ2 (e2−e2*)/(max e2−e2*)); a zero range contributes 0.
Eigen::VectorXf jointLikelihood(const Eigen::VectorXf& e1, const Eigen::VectorXf& e2, double mu1);

}  // namespace sht
