// Scale estimation by a one-dimensional discriminative correlation filter over scale (the scale
// filter of DSST: Danelljan, Häger, Khan, Felsberg, "Accurate Scale Estimation for Robust Visual
// Tracking", BMVC 2014). Not part of SHT: it fills a gap that docs/ACCURACY.md measures. The
// L2-RLS likelihood has its minimum at too small a box and cannot follow a target that shrinks;
// a filter trained discriminatively across scales, from samples at the wrong scales, does not
// share that bias.
//
// Written here because no packaged library exposes it: OpenCV's CSRT contains a DSST scale
// estimator, but only inside cv::TrackerCSRT, not as a reusable class. The parts come from
// libraries: HOG features from cv::HOGDescriptor, patches from cv::getRectSubPix and cv::resize,
// the DFT over scales as an Eigen matrix product (a few dozen points: cheaper than one cv::dft
// per feature row), the response's inverse DFT from cv::dft.
//
// The same filter also runs over aspect ratio (Axis::kAspect, not in DSST): sample k is the box
// with its height/width ratio multiplied by step^k at a constant area, so the filter finds how
// the target's shape changed where the scale filter finds only how its size did.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include "sht_tracker/params.hpp"

namespace sht {
namespace detail {
class WorkPool;  // src/core/work_pool.hpp
}

class ScaleFilter {
 public:
  /// What the samples vary: the box's size (DSST), or its aspect ratio at a constant area.
  enum class Axis { kScale, kAspect };
  explicit ScaleFilter(Axis axis = Axis::kScale) : axis_(axis) {}
  Axis axis() const { return axis_; }
  /// Trains the filter from scratch on the box of size w × h centred at (cx, cy) of `grey8`
  /// (CV_8UC1). The number of scales, their step and the HOG cell come from `params` and stay
  /// fixed until the next init.
  void init(const cv::Mat& grey8, const cv::Point2d& centre, const cv::Size2d& size,
            const Params& params);
  bool initialised() const { return initialised_; }
  /// Forgets the trained filter (initialised() becomes false); the axis stays.
  void reset();
  /// The scale factor (one of step^k, |k| ≤ scales/2) whose samples best match the filter, for
  /// the box of size w × h at (cx, cy); with Axis::kAspect, the factor of the height/width ratio
  /// (width / √factor, height · √factor). 1 when not initialised or the input is unusable.
  /// `pool` (optional) computes the samples' HOG in chunks on its threads: the same values for
  /// any pool size (also in update()).
  double detect(const cv::Mat& grey8, const cv::Point2d& centre, const cv::Size2d& size,
                const Params& params, detail::WorkPool* pool = nullptr);
  /// Blends the filter learnt at this box into the model with rate scale_filter_rate. Call it
  /// on the frame of the last detect(): when the box is the one detect() sampled, its samples
  /// are reused instead of computed again.
  void update(const cv::Mat& grey8, const cv::Point2d& centre, const cv::Size2d& size,
              const Params& params, detail::WorkPool* pool = nullptr);
  /// The response over scales of the last detect() (for tests and display).
  const std::vector<float>& lastResponse() const { return response_; }
  int numScales() const { return scales_; }
  double step() const { return step_; }

 private:
  // One scale sample's rectangle (getRectSubPix's size and centre) and its HOG.
  struct Sample {
    int width = 0, height = 0;
    cv::Point2f centre;
    std::vector<float> hog;
  };
  // Every scale's sample, and per scale the HOG to use: the sample's own or one of `reuse`.
  struct Samples {
    std::vector<Sample> samples;
    std::vector<const std::vector<float>*> hogs;
  };
  Samples sampleScales(const cv::Mat& grey8, const cv::Point2d& centre, const cv::Size2d& size,
                       const std::vector<Sample>* reuse, detail::WorkPool* pool) const;
  cv::Mat windowedFeatures(const std::vector<const std::vector<float>*>& hogs) const;
  // DFT over scales (row by row) of the HOG of every scale sample, one column per scale,
  // weighted by a Hann window over scale. Samples found in `reuse` (same rectangle, same frame)
  // are taken from it; `keep` receives every sample.
  bool spectrum(const cv::Mat& grey8, const cv::Point2d& centre, const cv::Size2d& size,
                cv::Mat* out, const std::vector<Sample>* reuse, std::vector<Sample>* keep,
                detail::WorkPool* pool);
  // The DFT of each row of `f` (features × scales, CV_32F): out is features × scales, CV_32FC2.
  void rowSpectra(const cv::Mat& f, cv::Mat* out) const;
  // Blends the filter of the spectrum `fh` into the model (rate 1: replaces it).
  void train(const cv::Mat& fh, double rate);

  Axis axis_ = Axis::kScale;
  bool initialised_ = false;
  int scales_ = 0;
  double step_ = 1.0;
  int cell_ = 4;
  cv::HOGDescriptor hog_;
  std::vector<float> window_;  // Hann window over scales
  cv::Mat g_hat_;              // DFT of the desired Gaussian response, 1 × scales, CV_32FC2
  // scales × 2(scales/2 + 1): cos and −sin columns of the real DFT over scales (rowSpectra).
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> dft_basis_;
  cv::Mat numerator_;          // conj(G)·F per feature row, features × scales, CV_32FC2
  cv::Mat denominator_;        // Σ_rows |F|², 1 × scales, CV_32F
  std::vector<float> response_;
  // The spectrum of the last detect() and its box, for update() on the same frame.
  cv::Mat last_spectrum_;
  cv::Point2d last_centre_;
  cv::Size2d last_size_;
  bool has_last_ = false;
  std::vector<Sample> last_samples_;  // the samples of the last detect(), for update()
};

}  // namespace sht
