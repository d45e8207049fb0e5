// A discriminative correlation filter over translation: a model of the target against its
// surroundings (not in SHT). The paper's observation model is generative: the L2-RLS templates
// know only what the target looks like, so a box that slides onto background resembling the
// target keeps scoring well. This filter is trained on the whole window around the target, with
// the surroundings as negatives (the multi-channel linear filter of DSST's translation part:
// Danelljan et al., BMVC 2014, on gradient-orientation and Lab colour cells), and its response
// scores the particles and the saliency candidates (tracker.cpp).
//
// Written here because OpenCV keeps its correlation filters inside cv::TrackerKCF/CSRT, with no
// access to the response map. The parts come from OpenCV: cv::Sobel, cv::cartToPolar, cv::resize
// (cell pooling), cv::cvtColor (Lab), cv::dft.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "sht_tracker/params.hpp"

namespace sht {

/// One detect()'s response over its window, with the geometry to read it at frame positions.
struct TranslationResponse {
  cv::Mat map;              // CV_32F, cell (w/2, h/2) is zero displacement
  cv::Point2d centre;       // frame position of the window centre
  double cell_px_x = 0.0;   // frame pixels per cell
  double cell_px_y = 0.0;
  cv::Point2d peak;         // sub-cell frame position of the maximum
  double peak_value = 0.0;
  double min_value = 0.0;
  double psr = 0.0;
  double filter_psr = 0.0;  // of the correlation filter alone, before the colour merge
  bool empty() const { return map.empty(); }
  /// The response at a frame position, bilinear between cells; min_value outside the window.
  double at(const cv::Point2d& p) const;
};

class TranslationFilter {
 public:
  /// Trains the filter from scratch on the box of size `size` centred at `centre` of `bgr`
  /// (CV_8UC3). The window (the box times 1 + translation_filter_padding) is resampled to a
  /// fixed model grid, so the filter follows the box's scale at detection.
  void init(const cv::Mat& bgr, const cv::Point2d& centre, const cv::Size2d& size,
            const Params& params);
  bool initialised() const { return initialised_; }
  void reset();

  /// The response over the window around `centre` for a box of `size`, kept as the last
  /// response, or with `out` written there instead (the last response stays). false when not
  /// initialised or the input is unusable (the response is then empty).
  bool detect(const cv::Mat& bgr, const cv::Point2d& centre, const cv::Size2d& size,
              const Params& params, TranslationResponse* out = nullptr);
  /// Of the last detect(): the peak's frame position (sub-cell), its value, and the
  /// peak-to-sidelobe ratio (peak minus the mean outside the peak's neighbourhood, over their
  /// standard deviation).
  bool hasResponse() const { return !last_.empty(); }
  cv::Point2d peak() const { return last_.peak; }
  double peakValue() const { return last_.peak_value; }
  double psr() const { return last_.psr; }
  /// The PSR of the correlation filter's own response (psr() without the colour merge).
  double filterPsr() const { return last_.filter_psr; }
  const TranslationResponse& lastResponse() const { return last_; }
  /// The last response at a frame position, bilinear between cells, divided by the peak value;
  /// the response's minimum divided by the peak outside the window. 0 without a response.
  double relativeResponseAt(const cv::Point2d& p) const;

  /// Blends the filter learnt at this box into the model with rate translation_filter_rate.
  void update(const cv::Mat& bgr, const cv::Point2d& centre, const cv::Size2d& size,
              const Params& params);
  /// The model grid (cells) and the response of the last detect() (for tests and display).
  cv::Size grid() const { return grid_; }
  const cv::Mat& response() const { return last_.map; }

 private:
  // Feature cells of the window of a box of `size` at `centre`, cosine-windowed, one DFT per
  // channel (CV_32FC2, full complex spectra).
  bool spectra(const cv::Mat& bgr, const cv::Point2d& centre, const cv::Size2d& size,
               std::vector<cv::Mat>* out);
  void orientationChannels();  // channels_ = the normalised orientation cells of resized_
  void appendLabChannels();    // channels_ += the Lab cells of resized_
  // The spectrum of the response to the window spectra `z`, and that response in space.
  cv::Mat responseSpectrum(const std::vector<cv::Mat>& z, const Params& params);
  cv::Mat centredResponse(const cv::Mat& y_hat) const;
  void train(const std::vector<cv::Mat>& f, double rate);
  // The filter A_c / (B + λ) cut to the target's cells times `support` in space, `floor` of it
  // kept outside (the background's shifts still train it, but it answers less from them).
  void buildMaskedFilter(float lambda, double support, float floor);
  // The colour model (Staple's: Bertinetto et al., CVPR 2016): RGB histograms of the target box
  // and of the rest of the window, blended with `rate`, on the window resized_ holds.
  void trainColour(double rate);
  // Per cell, the mean over a target-sized box of P(target | colour) on resized_.
  void colourResponse(cv::Mat* out);

  bool initialised_ = false;
  cv::Size grid_;          // cells of the model window
  cv::Size model_px_;      // pixels of the resampled window
  cv::Size window_px_;     // frame pixels of the window the last spectra() cut
  int cell_ = 4;
  double padding_ = 1.5;
  cv::Mat cosine_;         // Hann window over the cells, CV_32F
  cv::Mat g_hat_;          // DFT of the desired Gaussian response (peak at cell 0), CV_32FC2
  std::vector<cv::Mat> numerator_;  // G·conj(F_c) per channel, CV_32FC2
  cv::Mat denominator_;    // Σ_c |F_c|², CV_32F
  std::vector<cv::Mat> masked_;  // buildMaskedFilter's spectra (empty: to be built)
  float masked_lambda_ = 0.0f;
  double masked_support_ = 0.0;
  float masked_floor_ = 0.0f;
  TranslationResponse last_;  // of the last detect()
  std::vector<float> fg_hist_, bg_hist_;  // colour densities (sum 1), 32 bins per channel
  // Scratch buffers reused every frame.
  cv::Mat patch_, resized_, grey_, lab_, gx_, gy_, mag_, ang_, bins_, pooled_;
  std::vector<cv::Mat> channels_;
};

}  // namespace sht
