// Steerable pyramid (Simoncelli & Freeman 1995) in its Fourier-domain construction
// (Portilla & Simoncelli 2000, as in matlabPyrTools buildSFpyr): log-radial high/low-pass masks
// and angular masks ∝ cos^(K−1). No packaged library offers it, so it is written here; cv::dft
// does the transforms.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace sht {
namespace detail {
class WorkPool;  // src/core/work_pool.hpp
}

/// Real steerable pyramid of a single-channel image, built in the frequency domain.
///
/// Radial masks (r = |ω|/π, so r = 1 at Nyquist), with H(l) = cos(π/2·clamp(−l, 0, 1)) and
/// L(l) = sin(π/2·clamp(−l, 0, 1)), so H² + L² = 1:
///   high-pass residual  H0(r)  = H(log2 r)          (pass band r ∈ [0.5, 1])
///   scale j oriented    B_j(r) = L(log2 r)·Π_{i<j} L(log2 r + i + 1)·H(log2 r + j + 1)
///   low-pass residual   L(log2 r)·Π_{i<J} L(log2 r + i + 1)
/// Angular masks A_k(θ) = α·cos^(K−1)(θ − πk/K)·(−i)^(K−1), α² = 2^(2(K−1))((K−1)!)²/(K(2(K−1))!),
/// θ = atan2(ω_y, ω_x) with y pointing down the image rows. Σ|masks|² = 1: a tight frame, so the
/// synthesis (each band filtered again by its conjugate mask and summed) reproduces the image.
///
/// Scale j ≥ 1 is band-limited to r < 2^−j, so it is computed exactly on a cropped spectrum, i.e.
/// on a smaller grid (about size/2^j; bandSize()). Its samples are centre-aligned the way
/// cv::resize aligns pixels (grid pixel k ↔ image coordinate (k + 0.5)·size/grid − 0.5; a
/// sub-pixel phase shift in the masks takes care of it), so cv::resize back to the image size
/// puts every band in register with the image.
class SteerablePyramid {
 public:
  /// Prepares the masks for images of `size` with `scales` scales and `orientations` bands each.
  /// Throws std::invalid_argument, naming the value and the limit, when scales is outside
  /// [1, 6], orientations outside [1, 16], or a side is smaller than 2^(scales+1).
  void build(cv::Size size, int scales = 3, int orientations = 4);

  /// Decomposes a CV_32FC1 image of the built size. `bands` receives, in this order, the
  /// high-pass residual, then scale 0 orientations 0..K−1, scale 1 ..., and (when
  /// `with_lowpass`) last the low-pass residual: real CV_32F images of size bandSize(b).
  /// The vector's images are reused across calls (no allocation once sizes are settled).
  /// Throws std::invalid_argument if the pyramid is not built or the image does not fit it.
  /// `pool` (optional) runs the bands' inverse transforms on its threads, dealt by grid size:
  /// the same bands for any pool size.
  void decompose(const cv::Mat& image, std::vector<cv::Mat>* bands, bool with_lowpass = true,
                 detail::WorkPool* pool = nullptr);

  /// Synthesis: filters every band again by its conjugate mask and sums in the frequency
  /// domain. Exact (up to floating point) for the output of decompose with the low-pass
  /// residual; missing bands count as zero. Throws std::invalid_argument on a band whose size
  /// does not match bandSize().
  cv::Mat reconstruct(const std::vector<cv::Mat>& bands) const;

  /// Number of bands decompose returns with the low-pass residual: 2 + scales·orientations.
  int numBands() const { return 2 + scales_ * orientations_; }
  /// Index of the oriented band (scale, orientation) in the decompose output.
  int bandIndex(int scale, int orientation) const {
    return 1 + scale * orientations_ + orientation;
  }
  /// Grid size of band `band` (the image size for the high-pass residual and scale 0).
  cv::Size bandSize(int band) const;

  /// Frequency mask of band `band` (CV_32FC2, dft layout of bandSize(band), 1/N of the
  /// inverse transform included): the band is real(idft(crop(dft(image)) ⊙ mask)). For tests.
  const cv::Mat& mask(int band) const { return masks_.at(static_cast<size_t>(band)); }

  int scales() const { return scales_; }
  int orientations() const { return orientations_; }
  cv::Size size() const { return size_; }

 private:
  cv::Size size_;
  int scales_ = 0;
  int orientations_ = 0;
  std::vector<cv::Size> level_sizes_;    // grid of each scale (level 0: the image size)
  std::vector<int> band_level_;          // grid level each band is computed on
  std::vector<cv::Mat> masks_;           // one complex CV_32FC2 mask per band, dft layout, ×1/N
  std::vector<cv::Mat> ccs_factors_;     // level-0 bands: per-slot real factors of the CCS mask
  std::vector<bool> ccs_imaginary_;      // level-0 bands: the mask is i·factor (else factor)
  std::vector<cv::Mat> ccs_masks_;       // bands of levels ≥ 1: the mask in CCS layout
  cv::Mat spectrum_;                     // workspace: real (CCS) dft of the image
  std::vector<cv::Mat> cropped_;         // workspace: cropped CCS spectrum of each level ≥ 1
  std::vector<cv::Mat> products_;        // workspace per level: spectrum ⊙ mask
  std::vector<std::vector<cv::Mat>> part_products_;  // the same for a pool's parts 1, 2, ...
};

}  // namespace sht
