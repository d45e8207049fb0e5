// Steerable pyramid (Simoncelli & Freeman 1995) in its Fourier-domain construction
// (Portilla & Simoncelli 2000): log-radial high/low-pass masks and angular masks ∝ cos^(K−1).
// No packaged library offers it, so it is written here; cv::dft does the transforms.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace sht {

class SteerablePyramid {
 public:
  /// Prepares the masks for images of `size` with `scales` scales and `orientations` bands each.
  void build(cv::Size size, int scales = 3, int orientations = 4);

  /// Decomposes a CV_32F image of the built size. `bands` receives, in this order, the
  /// high-pass residual, then scale 0 orientations 0..K−1, scale 1 ..., and last the low-pass
  /// residual: 1 + scales·orientations + 1 real CV_32F images, each of the input size
  /// (the subbands are kept at full resolution: the masks are applied, not subsampled).
  void decompose(const cv::Mat& image, std::vector<cv::Mat>* bands) const;

  /// Sums the bands back (exact for this tight frame up to floating point).
  cv::Mat reconstruct(const std::vector<cv::Mat>& bands) const;

  int scales() const { return scales_; }
  int orientations() const { return orientations_; }
  cv::Size size() const { return size_; }

 private:
  cv::Size size_;
  int scales_ = 0;
  int orientations_ = 0;
  std::vector<cv::Mat> masks_;  // one real frequency mask per band, CV_32F, dft layout
};

}  // namespace sht
