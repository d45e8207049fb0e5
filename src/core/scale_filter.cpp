#include "sht_tracker/scale_filter.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Core>
#include <opencv2/imgproc.hpp>

#include "work_pool.hpp"

namespace sht {
namespace {

// Side of the square every scale sample is resized to before HOG (DSST resizes to a fixed
// model size for the same reason: the features of all scales must have one length).
constexpr int kModelSide = 32;
constexpr int kHogBins = 9;
constexpr double kPi = 3.14159265358979323846;

bool usable(const cv::Mat& grey8, const cv::Point2d& c, const cv::Size2d& s) {
  return !grey8.empty() && grey8.type() == CV_8UC1 && std::isfinite(c.x) && std::isfinite(c.y) &&
         std::isfinite(s.width) && std::isfinite(s.height) && s.width > 0.0 && s.height > 0.0;
}

}  // namespace

void ScaleFilter::init(const cv::Mat& grey8, const cv::Point2d& centre, const cv::Size2d& size,
                       const Params& params) {
  initialised_ = false;
  scales_ = std::max(3, params.scale_filter_scales | 1);  // odd: one sample at the current scale
  step_ = params.scale_filter_step;
  cell_ = params.scale_filter_cell;
  has_last_ = false;
  hog_ = cv::HOGDescriptor(cv::Size(kModelSide, kModelSide), cv::Size(2 * cell_, 2 * cell_),
                           cv::Size(cell_, cell_), cv::Size(cell_, cell_), kHogBins);
  window_.resize(static_cast<size_t>(scales_));
  for (int k = 0; k < scales_; ++k) {
    window_[static_cast<size_t>(k)] =
        static_cast<float>(0.5 * (1.0 - std::cos(2.0 * kPi * k / (scales_ - 1))));
  }
  // Desired response: a Gaussian over the scale index, σ = √S / 4 (DSST's scale_sigma_factor).
  cv::Mat g(1, scales_, CV_32F);
  const double sigma = std::sqrt(static_cast<double>(scales_)) / 4.0;
  for (int k = 0; k < scales_; ++k) {
    const double d = k - scales_ / 2;
    g.at<float>(0, k) = static_cast<float>(std::exp(-0.5 * d * d / (sigma * sigma)));
  }
  cv::dft(g, g_hat_, cv::DFT_ROWS | cv::DFT_COMPLEX_OUTPUT);
  // The real DFT over scales as a matrix: column 2k is cos(2πjk/S), column 2k+1 is −sin, for the
  // S/2 + 1 frequencies a real row needs (the others are their conjugates).
  const int half = scales_ / 2 + 1;
  dft_basis_.resize(scales_, 2 * half);
  for (int j = 0; j < scales_; ++j) {
    for (int k = 0; k < half; ++k) {
      const double a = 2.0 * kPi * static_cast<double>((j * k) % scales_) / scales_;
      dft_basis_(j, 2 * k) = static_cast<float>(std::cos(a));
      dft_basis_(j, 2 * k + 1) = static_cast<float>(-std::sin(a));
    }
  }
  numerator_.release();
  denominator_.release();
  if (!usable(grey8, centre, size)) return;
  cv::Mat fh;
  if (spectrum(grey8, centre, size, &fh, nullptr, nullptr, nullptr)) train(fh, 1.0);
  initialised_ = !numerator_.empty();
}

void ScaleFilter::reset() {
  initialised_ = false;
  has_last_ = false;
  last_samples_.clear();
  numerator_.release();
  denominator_.release();
  response_.clear();
}

// Every scale's rectangle and HOG, each independent of the others: with a pool, chunks of
// scales run on its threads (HOGDescriptor::compute is const), the same values.
ScaleFilter::Samples ScaleFilter::sampleScales(const cv::Mat& grey8, const cv::Point2d& centre,
                                               const cv::Size2d& size,
                                               const std::vector<Sample>* reuse,
                                               detail::WorkPool* pool) const {
  Samples out;
  out.samples.resize(static_cast<size_t>(scales_));
  out.hogs.assign(static_cast<size_t>(scales_), nullptr);
  auto sample = [&](int begin, int end) {
    cv::Mat patch, small;
    for (int k = begin; k < end; ++k) {
      const double a = std::pow(step_, k - scales_ / 2);
      // kScale: both sides × a. kAspect: height/width × a at the same area.
      const double aw = axis_ == Axis::kScale ? a : 1.0 / std::sqrt(a);
      const double ah = axis_ == Axis::kScale ? a : std::sqrt(a);
      const int w = std::max(4, static_cast<int>(std::lround(size.width * aw)));
      const int h = std::max(4, static_cast<int>(std::lround(size.height * ah)));
      const cv::Point2f c(static_cast<float>(centre.x), static_cast<float>(centre.y));
      Sample& s = out.samples[static_cast<size_t>(k)];
      s.width = w;
      s.height = h;
      s.centre = c;
      // A sample of the same frame with the same rectangle has the same HOG: update() after a
      // detect() that changed the scale finds most of its samples among detect()'s.
      const std::vector<float>*& d = out.hogs[static_cast<size_t>(k)];
      if (reuse) {
        for (const Sample& r : *reuse) {
          if (r.width == w && r.height == h && r.centre == c) {
            d = &r.hog;
            break;
          }
        }
      }
      if (!d) {
        // Outside the image getRectSubPix replicates the border.
        cv::getRectSubPix(grey8, cv::Size(w, h), c, patch);
        cv::resize(patch, small, cv::Size(kModelSide, kModelSide), 0, 0, cv::INTER_AREA);
        hog_.compute(small, s.hog);
        d = &s.hog;
      }
    }
  };
  if (pool && pool->size() > 1) {
    pool->run(scales_, sample);
  } else {
    sample(0, scales_);
  }
  return out;
}

// The HOGs side by side, one column per scale, times the Hann window over scales (empty when a
// HOG is empty or the lengths differ).
cv::Mat ScaleFilter::windowedFeatures(const std::vector<const std::vector<float>*>& hogs) const {
  cv::Mat f;
  for (int k = 0; k < scales_; ++k) {
    const std::vector<float>* d = hogs[static_cast<size_t>(k)];
    if (d->empty()) return cv::Mat();
    if (f.empty()) f.create(static_cast<int>(d->size()), scales_, CV_32F);
    if (static_cast<int>(d->size()) != f.rows) return cv::Mat();
    const float wk = window_[static_cast<size_t>(k)];
    for (int i = 0; i < f.rows; ++i) f.at<float>(i, k) = (*d)[static_cast<size_t>(i)] * wk;
  }
  return f;
}

bool ScaleFilter::spectrum(const cv::Mat& grey8, const cv::Point2d& centre,
                           const cv::Size2d& size, cv::Mat* out,
                           const std::vector<Sample>* reuse, std::vector<Sample>* keep,
                           detail::WorkPool* pool) {
  out->release();
  if (keep) keep->clear();
  Samples taken = sampleScales(grey8, centre, size, reuse, pool);
  const cv::Mat f = windowedFeatures(taken.hogs);
  if (f.empty()) return false;
  if (keep) {
    for (int k = 0; k < scales_; ++k) {
      Sample& s = taken.samples[static_cast<size_t>(k)];
      if (taken.hogs[static_cast<size_t>(k)] != &s.hog) s.hog = *taken.hogs[static_cast<size_t>(k)];
    }
    *keep = std::move(taken.samples);
  }
  rowSpectra(f, out);
  return true;
}

// The DFT of every row of `f` (features × scales, CV_32F) as one matrix product with the DFT
// basis: 1764 rows of 33 points cost cv::dft(DFT_ROWS) about five times as much, row by row.
void ScaleFilter::rowSpectra(const cv::Mat& f, cv::Mat* out) const {
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const cv::Mat fc = f.isContinuous() ? f : f.clone();
  const Eigen::Map<const RowMajor> rows(fc.ptr<float>(), fc.rows, fc.cols);
  const RowMajor halves = rows * dft_basis_;
  const int half = scales_ / 2 + 1;
  out->create(f.rows, scales_, CV_32FC2);
  for (int i = 0; i < f.rows; ++i) {
    const float* h = halves.data() + static_cast<std::ptrdiff_t>(i) * halves.cols();
    cv::Vec2f* o = out->ptr<cv::Vec2f>(i);
    for (int k = 0; k < half; ++k) {
      o[k] = cv::Vec2f(h[2 * k], h[2 * k + 1]);
      if (k > 0 && scales_ - k >= half) o[scales_ - k] = cv::Vec2f(h[2 * k], -h[2 * k + 1]);
    }
  }
}

void ScaleFilter::train(const cv::Mat& fh, double rate) {
  cv::Mat num(fh.size(), CV_32FC2);
  cv::Mat den = cv::Mat::zeros(1, scales_, CV_32F);
  for (int i = 0; i < fh.rows; ++i) {
    for (int k = 0; k < scales_; ++k) {
      const cv::Vec2f F = fh.at<cv::Vec2f>(i, k);
      const cv::Vec2f G = g_hat_.at<cv::Vec2f>(0, k);
      num.at<cv::Vec2f>(i, k) = cv::Vec2f(G[0] * F[0] + G[1] * F[1], G[0] * F[1] - G[1] * F[0]);
      den.at<float>(0, k) += F[0] * F[0] + F[1] * F[1];  // conj(G)·F above, |F|² here
    }
  }
  if (numerator_.empty() || rate >= 1.0) {
    numerator_ = num;
    denominator_ = den;
  } else {
    const double r = std::min(std::max(rate, 0.0), 1.0);
    numerator_ = (1.0 - r) * numerator_ + r * num;
    denominator_ = (1.0 - r) * denominator_ + r * den;
  }
}

double ScaleFilter::detect(const cv::Mat& grey8, const cv::Point2d& centre,
                           const cv::Size2d& size, const Params& params,
                           detail::WorkPool* pool) {
  response_.clear();
  has_last_ = false;
  if (!initialised_ || !usable(grey8, centre, size)) return 1.0;
  cv::Mat& zh = last_spectrum_;
  last_samples_.clear();
  if (!spectrum(grey8, centre, size, &zh, nullptr, &last_samples_, pool) ||
      zh.rows != numerator_.rows) {
    last_samples_.clear();
    return 1.0;
  }
  has_last_ = true;
  last_centre_ = centre;
  last_size_ = size;
  // Response Y = IDFT(Σ_rows conj(A)·Z / (B + λ)), A = the numerator, B = the denominator.
  cv::Mat y_hat = cv::Mat::zeros(1, scales_, CV_32FC2);
  for (int i = 0; i < zh.rows; ++i) {
    for (int k = 0; k < scales_; ++k) {
      const cv::Vec2f A = numerator_.at<cv::Vec2f>(i, k);
      const cv::Vec2f Z = zh.at<cv::Vec2f>(i, k);
      y_hat.at<cv::Vec2f>(0, k) +=
          cv::Vec2f(A[0] * Z[0] + A[1] * Z[1], A[0] * Z[1] - A[1] * Z[0]);
    }
  }
  for (int k = 0; k < scales_; ++k) {
    y_hat.at<cv::Vec2f>(0, k) *=
        1.0f / (denominator_.at<float>(0, k) + static_cast<float>(params.scale_filter_lambda));
  }
  cv::Mat y;
  cv::dft(y_hat, y, cv::DFT_ROWS | cv::DFT_INVERSE | cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  response_.assign(y.ptr<float>(0), y.ptr<float>(0) + scales_);
  cv::Point best;
  cv::minMaxLoc(y, nullptr, nullptr, nullptr, &best);
  // scale_filter_max_steps: the peak among the samples within that many steps of 1 only.
  const int reach = params.scale_filter_max_steps;
  if (reach > 0 && reach < scales_ / 2) {
    const int lo = scales_ / 2 - reach;
    cv::minMaxLoc(y.colRange(lo, scales_ / 2 + reach + 1), nullptr, nullptr, nullptr, &best);
    best.x += lo;
  }
  double offset = 0.0;
  if (params.scale_filter_interpolate && best.x > 0 && best.x + 1 < scales_) {
    const double l = response_[best.x - 1], c = response_[best.x], r = response_[best.x + 1];
    const double curvature = l - 2.0 * c + r;  // < 0 at a strict maximum
    if (curvature < 0.0) offset = std::clamp(0.5 * (l - r) / curvature, -0.5, 0.5);
  }
  const double factor = std::pow(step_, best.x - scales_ / 2 + offset);
  return std::isfinite(factor) ? factor : 1.0;
}

void ScaleFilter::update(const cv::Mat& grey8, const cv::Point2d& centre, const cv::Size2d& size,
                         const Params& params, detail::WorkPool* pool) {
  if (!initialised_ || !usable(grey8, centre, size)) return;
  // The box detect() just sampled (the scale filter kept the scale): its spectrum is reused.
  const bool same = has_last_ && centre == last_centre_ && size == last_size_;
  cv::Mat fresh;
  if (same) {
    train(last_spectrum_, params.scale_filter_rate);
  } else if (spectrum(grey8, centre, size, &fresh, has_last_ ? &last_samples_ : nullptr,
                      nullptr, pool)) {
    train(fresh, params.scale_filter_rate);
  }
  has_last_ = false;
  last_samples_.clear();
}

}  // namespace sht
