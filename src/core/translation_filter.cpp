#include "sht_tracker/translation_filter.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace sht {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Square root of the model window's area in pixels: every window is resampled to about this
// size, so the cost per frame does not depend on the target's size (32×32 cells of 4 px).
constexpr double kModelSide = 128.0;
constexpr int kOrientations = 9;           // unsigned gradient orientations over [0, π)
constexpr int kChannels = kOrientations + 3;  // + Lab
constexpr int kMinCells = 6;
constexpr int kColourBins = 32 * 32 * 32;

inline int colourBin(const cv::Vec3b& c) { return (c[0] >> 3) << 10 | (c[1] >> 3) << 5 | c[2] >> 3; }

bool usable(const cv::Mat& bgr, const cv::Point2d& c, const cv::Size2d& s) {
  return !bgr.empty() && bgr.type() == CV_8UC3 && std::isfinite(c.x) && std::isfinite(c.y) &&
         std::isfinite(s.width) && std::isfinite(s.height) && s.width >= 1.0 && s.height >= 1.0;
}

// a · conj(b) and a · b for full complex spectra (CV_32FC2).
inline cv::Vec2f mulConj(const cv::Vec2f& a, const cv::Vec2f& b) {
  return {a[0] * b[0] + a[1] * b[1], a[1] * b[0] - a[0] * b[1]};
}
inline cv::Vec2f mul(const cv::Vec2f& a, const cv::Vec2f& b) {
  return {a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]};
}

}  // namespace

void TranslationFilter::reset() {
  initialised_ = false;
  numerator_.clear();
  denominator_.release();
  masked_.clear();
  last_ = TranslationResponse();
}

void TranslationFilter::init(const cv::Mat& bgr, const cv::Point2d& centre,
                             const cv::Size2d& size, const Params& params) {
  reset();
  if (!usable(bgr, centre, size)) return;
  cell_ = params.translation_filter_cell;
  padding_ = params.translation_filter_padding;
  // A small target's window is widened to translation_filter_min_window pixels: it moves as
  // many pixels a frame as a large one (a panning camera), not as many target sizes.
  const double side = std::sqrt(size.width * size.height);
  if (params.translation_filter_min_window > 0.0 && side > 0.0 &&
      side * (1.0 + padding_) < params.translation_filter_min_window) {
    padding_ = params.translation_filter_min_window / side - 1.0;
  }
  const double ww = size.width * (1.0 + padding_);
  const double wh = size.height * (1.0 + padding_);
  const double m = kModelSide / std::sqrt(ww * wh);
  grid_ = cv::Size(std::max(kMinCells, static_cast<int>(std::lround(ww * m / cell_))),
                   std::max(kMinCells, static_cast<int>(std::lround(wh * m / cell_))));
  model_px_ = cv::Size(grid_.width * cell_, grid_.height * cell_);
  cv::createHanningWindow(cosine_, grid_, CV_32F);
  // Desired response: a Gaussian peak at cell (0, 0) (no displacement), wrapped round.
  const double tw = grid_.width / (1.0 + padding_);
  const double th = grid_.height / (1.0 + padding_);
  const double sigma = std::max(0.5, params.translation_filter_sigma * std::sqrt(tw * th));
  cv::Mat g(grid_, CV_32F);
  for (int y = 0; y < grid_.height; ++y) {
    const int dy = y <= grid_.height / 2 ? y : y - grid_.height;
    for (int x = 0; x < grid_.width; ++x) {
      const int dx = x <= grid_.width / 2 ? x : x - grid_.width;
      g.at<float>(y, x) = static_cast<float>(std::exp(-0.5 * (dx * dx + dy * dy) / (sigma * sigma)));
    }
  }
  cv::dft(g, g_hat_, cv::DFT_COMPLEX_OUTPUT);
  std::vector<cv::Mat> f;
  if (!spectra(bgr, centre, size, &f)) return;
  train(f, 1.0);
  fg_hist_.clear();
  bg_hist_.clear();
  trainColour(1.0);
  initialised_ = true;
}

bool TranslationFilter::spectra(const cv::Mat& bgr, const cv::Point2d& centre,
                                const cv::Size2d& size, std::vector<cv::Mat>* out) {
  out->clear();
  const int ww = std::max(model_px_.width / 4,
                          static_cast<int>(std::lround(size.width * (1.0 + padding_))));
  const int wh = std::max(model_px_.height / 4,
                          static_cast<int>(std::lround(size.height * (1.0 + padding_))));
  if (ww > 4 * 16384 || wh > 4 * 16384) return false;
  window_px_ = cv::Size(ww, wh);
  // Outside the image getRectSubPix replicates the border.
  cv::getRectSubPix(bgr, cv::Size(ww, wh),
                    cv::Point2f(static_cast<float>(centre.x), static_cast<float>(centre.y)), patch_);
  const bool shrink = ww * wh > model_px_.area();
  cv::resize(patch_, resized_, model_px_, 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);

  orientationChannels();
  appendLabChannels();

  out->resize(kChannels);
  for (int k = 0; k < kChannels; ++k) {
    cv::Mat w = channels_[static_cast<size_t>(k)].mul(cosine_);
    cv::dft(w, (*out)[static_cast<size_t>(k)], cv::DFT_COMPLEX_OUTPUT);
  }
  return true;
}

// Gradient orientation histograms per pixel of resized_ (9 unsigned bins, linear between
// bins), pooled over the cells by area resampling, then divided by the gradient energy of the
// 3×3 cells around (HOG's block normalisation, in one step): the first channels_.
void TranslationFilter::orientationChannels() {
  cv::cvtColor(resized_, grey_, cv::COLOR_BGR2GRAY);
  grey_.convertTo(grey_, CV_32F, 1.0 / 255.0);
  cv::Sobel(grey_, gx_, CV_32F, 1, 0, 1);
  cv::Sobel(grey_, gy_, CV_32F, 0, 1, 1);
  cv::cartToPolar(gx_, gy_, mag_, ang_);
  bins_.create(model_px_.height, model_px_.width, CV_32FC(kOrientations));
  const float per_bin = static_cast<float>(kOrientations / kPi);
  for (int y = 0; y < model_px_.height; ++y) {
    const float* m = mag_.ptr<float>(y);
    const float* a = ang_.ptr<float>(y);
    float* b = bins_.ptr<float>(y);
    for (int x = 0; x < model_px_.width; ++x, b += kOrientations) {
      float t = a[x] * per_bin;  // [0, 18): unsigned, so fold by 9
      if (t >= kOrientations) t -= kOrientations;
      if (t >= kOrientations) t = 0.0f;
      const int i0 = static_cast<int>(t);
      const float frac = t - static_cast<float>(i0);
      std::fill(b, b + kOrientations, 0.0f);
      b[i0] = m[x] * (1.0f - frac);
      b[(i0 + 1) % kOrientations] = m[x] * frac;
    }
  }
  cv::resize(bins_, pooled_, grid_, 0, 0, cv::INTER_AREA);
  cv::split(pooled_, channels_);
  cv::Mat energy = cv::Mat::zeros(grid_, CV_32F);
  for (const cv::Mat& c : channels_) cv::accumulateSquare(c, energy);
  cv::boxFilter(energy, energy, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), true,
                cv::BORDER_REPLICATE);
  cv::sqrt(energy, energy);
  energy += 1e-3;
  for (cv::Mat& c : channels_) cv::divide(c, energy, c);
}

// Colour: Lab per cell of resized_, centred and scaled to the orientation channels' range.
void TranslationFilter::appendLabChannels() {
  cv::cvtColor(resized_, lab_, cv::COLOR_BGR2Lab);
  cv::Mat lab_cells;
  cv::resize(lab_, lab_cells, grid_, 0, 0, cv::INTER_AREA);
  std::vector<cv::Mat> lab;
  cv::split(lab_cells, lab);
  for (cv::Mat& c : lab) {
    cv::Mat f;
    c.convertTo(f, CV_32F, 1.0 / 255.0, -0.5);
    channels_.push_back(f);
  }
}

void TranslationFilter::trainColour(double rate) {
  std::vector<float> fg(kColourBins, 0.0f), bg(kColourBins, 0.0f);
  const double tw = model_px_.width / (1.0 + padding_), th = model_px_.height / (1.0 + padding_);
  const int x0 = static_cast<int>(std::lround(0.5 * (model_px_.width - tw)));
  const int y0 = static_cast<int>(std::lround(0.5 * (model_px_.height - th)));
  const int x1 = model_px_.width - x0, y1 = model_px_.height - y0;
  double nf = 0.0, nb = 0.0;
  for (int y = 0; y < resized_.rows; ++y) {
    const cv::Vec3b* row = resized_.ptr<cv::Vec3b>(y);
    for (int x = 0; x < resized_.cols; ++x) {
      const bool inside = x >= x0 && x < x1 && y >= y0 && y < y1;
      (inside ? fg : bg)[static_cast<size_t>(colourBin(row[x]))] += 1.0f;
      (inside ? nf : nb) += 1.0;
    }
  }
  if (nf <= 0.0 || nb <= 0.0) return;
  for (float& v : fg) v = static_cast<float>(v / nf);
  for (float& v : bg) v = static_cast<float>(v / nb);
  if (fg_hist_.empty() || rate >= 1.0) {
    fg_hist_ = fg;
    bg_hist_ = bg;
    return;
  }
  const float r = static_cast<float>(std::min(std::max(rate, 0.0), 1.0));
  for (size_t i = 0; i < fg.size(); ++i) {
    fg_hist_[i] = (1.0f - r) * fg_hist_[i] + r * fg[i];
    bg_hist_[i] = (1.0f - r) * bg_hist_[i] + r * bg[i];
  }
}

void TranslationFilter::colourResponse(cv::Mat* out) {
  cv::Mat prob(resized_.size(), CV_32F);
  for (int y = 0; y < resized_.rows; ++y) {
    const cv::Vec3b* row = resized_.ptr<cv::Vec3b>(y);
    float* p = prob.ptr<float>(y);
    for (int x = 0; x < resized_.cols; ++x) {
      const size_t b = static_cast<size_t>(colourBin(row[x]));
      const float f = fg_hist_[b], g = bg_hist_[b];
      p[x] = f + g > 0.0f ? f / (f + g) : 0.5f;  // a colour seen in neither: no evidence
    }
  }
  cv::Mat cells;
  cv::resize(prob, cells, grid_, 0, 0, cv::INTER_AREA);
  const int tw = std::max(1, static_cast<int>(std::lround(grid_.width / (1.0 + padding_))));
  const int th = std::max(1, static_cast<int>(std::lround(grid_.height / (1.0 + padding_))));
  cv::boxFilter(cells, *out, CV_32F, cv::Size(tw, th), cv::Point(-1, -1), true,
                cv::BORDER_CONSTANT);
}

void TranslationFilter::train(const std::vector<cv::Mat>& f, double rate) {
  masked_.clear();
  std::vector<cv::Mat> num(f.size());
  cv::Mat den = cv::Mat::zeros(grid_, CV_32F);
  for (size_t k = 0; k < f.size(); ++k) {
    num[k].create(grid_, CV_32FC2);
    for (int y = 0; y < grid_.height; ++y) {
      const cv::Vec2f* F = f[k].ptr<cv::Vec2f>(y);
      const cv::Vec2f* G = g_hat_.ptr<cv::Vec2f>(y);
      cv::Vec2f* A = num[k].ptr<cv::Vec2f>(y);
      float* B = den.ptr<float>(y);
      for (int x = 0; x < grid_.width; ++x) {
        A[x] = mulConj(G[x], F[x]);
        B[x] += F[x][0] * F[x][0] + F[x][1] * F[x][1];
      }
    }
  }
  if (numerator_.empty() || rate >= 1.0) {
    numerator_ = num;
    denominator_ = den;
    return;
  }
  const double r = std::min(std::max(rate, 0.0), 1.0);
  for (size_t k = 0; k < f.size(); ++k) {
    cv::addWeighted(numerator_[k], 1.0 - r, num[k], r, 0.0, numerator_[k]);
  }
  cv::addWeighted(denominator_, 1.0 - r, den, r, 0.0, denominator_);
}

void TranslationFilter::buildMaskedFilter(float lambda, double support, float floor) {
  // The filter's support: the target's cells (times `support`) around the window's centre,
  // where the spatial filter G·conj(F)/(B + λ) holds the target (conj flips the window).
  cv::Mat mask(grid_, CV_32FC2);
  const double hw = 0.5 * support * grid_.width / (1.0 + padding_);
  const double hh = 0.5 * support * grid_.height / (1.0 + padding_);
  for (int y = 0; y < grid_.height; ++y) {
    const int dy = y - grid_.height / 2;
    for (int x = 0; x < grid_.width; ++x) {
      const int dx = x - grid_.width / 2;
      const float m = std::abs(dx) <= hw && std::abs(dy) <= hh ? 1.0f : floor;
      mask.at<cv::Vec2f>(y, x) = cv::Vec2f(m, m);
    }
  }
  masked_.resize(numerator_.size());
  cv::Mat h, spatial;
  for (size_t k = 0; k < numerator_.size(); ++k) {
    h.create(grid_, CV_32FC2);
    for (int y = 0; y < grid_.height; ++y) {
      const cv::Vec2f* A = numerator_[k].ptr<cv::Vec2f>(y);
      const float* B = denominator_.ptr<float>(y);
      cv::Vec2f* H = h.ptr<cv::Vec2f>(y);
      for (int x = 0; x < grid_.width; ++x) H[x] = A[x] * (1.0f / (B[x] + lambda));
    }
    cv::dft(h, spatial, cv::DFT_INVERSE | cv::DFT_SCALE);
    spatial = spatial.mul(mask);
    cv::dft(spatial, masked_[k]);
  }
  masked_lambda_ = lambda;
  masked_support_ = support;
  masked_floor_ = floor;
}

namespace {

// Y_row += Σ_c H_c·Z_c on row y, for the filters H_c (masked or the numerators A_c).
void addProducts(const std::vector<cv::Mat>& h, const std::vector<cv::Mat>& z, int y, int width,
                 cv::Vec2f* Y) {
  for (size_t k = 0; k < z.size(); ++k) {
    const cv::Vec2f* H = h[k].ptr<cv::Vec2f>(y);
    const cv::Vec2f* Z = z[k].ptr<cv::Vec2f>(y);
    for (int x = 0; x < width; ++x) Y[x] += mul(H[x], Z[x]);
  }
}

// The peak of `map` to a fraction of a cell: a parabola through the peak and its two
// neighbours on each axis.
cv::Point2d subCellPeak(const cv::Mat& map, cv::Point best, double vmax) {
  auto offset = [](double l, double c, double r) {
    const double d = l - 2.0 * c + r;
    return d < 0.0 ? std::max(-0.5, std::min(0.5, 0.5 * (l - r) / d)) : 0.0;
  };
  double px = best.x, py = best.y;
  if (best.x > 0 && best.x + 1 < map.cols) {
    px += offset(map.at<float>(best.y, best.x - 1), vmax, map.at<float>(best.y, best.x + 1));
  }
  if (best.y > 0 && best.y + 1 < map.rows) {
    py += offset(map.at<float>(best.y - 1, best.x), vmax, map.at<float>(best.y + 1, best.x));
  }
  return {px, py};
}

// Peak-to-sidelobe ratio of `map`, the sidelobe being the cells farther than r from the peak.
double peakToSidelobe(const cv::Mat& map, cv::Point best, double vmax, int r) {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int y = 0; y < map.rows; ++y) {
    const float* row = map.ptr<float>(y);
    for (int x = 0; x < map.cols; ++x) {
      if (std::abs(x - best.x) <= r && std::abs(y - best.y) <= r) continue;
      sum += row[x];
      sum2 += static_cast<double>(row[x]) * row[x];
      ++n;
    }
  }
  const double mean = n > 0 ? sum / n : 0.0;
  const double sd = n > 0 ? std::sqrt(std::max(0.0, sum2 / n - mean * mean)) : 0.0;
  return sd > 1e-12 ? (vmax - mean) / sd : 0.0;
}

}  // namespace

// Y = Σ_c A_c·Z_c / (B + λ); A_c = G·conj(F_c), B = Σ_c |F_c|² (or Σ_c H_c·Z_c with the masked
// filters H_c when translation_filter_support > 0).
cv::Mat TranslationFilter::responseSpectrum(const std::vector<cv::Mat>& z, const Params& params) {
  cv::Mat y_hat = cv::Mat::zeros(grid_, CV_32FC2);
  const float lambda = static_cast<float>(params.translation_filter_lambda);
  const double support = params.translation_filter_support;
  if (support > 0.0) {
    const float floor = static_cast<float>(params.translation_filter_support_floor);
    if (masked_.empty() || masked_lambda_ != lambda || masked_support_ != support ||
        masked_floor_ != floor) {
      buildMaskedFilter(lambda, support, floor);
    }
    for (int y = 0; y < grid_.height; ++y) {
      addProducts(masked_, z, y, grid_.width, y_hat.ptr<cv::Vec2f>(y));
    }
  } else {
    for (int y = 0; y < grid_.height; ++y) {
      cv::Vec2f* Y = y_hat.ptr<cv::Vec2f>(y);
      addProducts(numerator_, z, y, grid_.width, Y);
      const float* B = denominator_.ptr<float>(y);
      for (int x = 0; x < grid_.width; ++x) Y[x] *= 1.0f / (B[x] + lambda);
    }
  }
  return y_hat;
}

// The response in space, shifted so that cell (w/2, h/2) is no displacement.
cv::Mat TranslationFilter::centredResponse(const cv::Mat& y_hat) const {
  cv::Mat wrapped, map(grid_, CV_32F);
  cv::dft(y_hat, wrapped, cv::DFT_INVERSE | cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  const int hx = grid_.width / 2, hy = grid_.height / 2;
  for (int y = 0; y < grid_.height; ++y) {
    const float* src = wrapped.ptr<float>(y);
    float* dst = map.ptr<float>((y + hy) % grid_.height);
    for (int x = 0; x < grid_.width; ++x) dst[(x + hx) % grid_.width] = src[x];
  }
  return map;
}

bool TranslationFilter::detect(const cv::Mat& bgr, const cv::Point2d& centre,
                               const cv::Size2d& size, const Params& params,
                               TranslationResponse* out) {
  TranslationResponse& res = out ? *out : last_;
  res.map.release();
  if (!initialised_ || !usable(bgr, centre, size)) return false;
  std::vector<cv::Mat> z;
  if (!spectra(bgr, centre, size, &z) || z.size() != numerator_.size()) return false;
  res.map = centredResponse(responseSpectrum(z, params));
  // The sidelobe outside a radius of a fifth of the target's cells.
  const int r = std::max(1, static_cast<int>(std::lround(0.2 * std::min(grid_.width, grid_.height) /
                                                          (1.0 + padding_) + 1.0)));
  // Staple's merge: the filter's response and the colour model's, linearly. The filter's own
  // PSR is kept apart: the colour term widens the peak, which lowers the merged map's PSR.
  const double alpha = params.translation_filter_colour_weight;
  const bool merge = alpha > 0.0 && !fg_hist_.empty();
  if (merge) {
    double fmax = 0.0;
    cv::Point fbest;
    cv::minMaxLoc(res.map, nullptr, &fmax, nullptr, &fbest);
    res.filter_psr = peakToSidelobe(res.map, fbest, fmax, r);
    cv::Mat colour;
    colourResponse(&colour);
    cv::addWeighted(res.map, 1.0 - alpha, colour, alpha, 0.0, res.map);
  }
  res.centre = centre;
  // The window spectra() cut (at least a quarter of the model's side): its cells in pixels.
  res.cell_px_x = static_cast<double>(window_px_.width) / grid_.width;
  res.cell_px_y = static_cast<double>(window_px_.height) / grid_.height;

  double vmin = 0.0, vmax = 0.0;
  cv::Point best;
  cv::minMaxLoc(res.map, &vmin, &vmax, nullptr, &best);
  const cv::Point2d p = subCellPeak(res.map, best, vmax);
  const int hx = grid_.width / 2, hy = grid_.height / 2;
  res.peak = cv::Point2d(centre.x + (p.x - hx) * res.cell_px_x,
                         centre.y + (p.y - hy) * res.cell_px_y);
  res.peak_value = vmax;
  res.min_value = vmin;
  res.psr = peakToSidelobe(res.map, best, vmax, r);
  if (!merge) res.filter_psr = res.psr;
  return true;
}

double TranslationResponse::at(const cv::Point2d& p) const {
  if (map.empty()) return 0.0;
  const double u = (p.x - centre.x) / cell_px_x + map.cols / 2;
  const double v = (p.y - centre.y) / cell_px_y + map.rows / 2;
  if (!(u >= 0.0 && v >= 0.0 && u <= map.cols - 1 && v <= map.rows - 1)) return min_value;
  const int x0 = std::min(static_cast<int>(u), map.cols - 2);
  const int y0 = std::min(static_cast<int>(v), map.rows - 2);
  const double fx = u - x0, fy = v - y0;
  const double top = (1.0 - fx) * map.at<float>(y0, x0) + fx * map.at<float>(y0, x0 + 1);
  const double bottom = (1.0 - fx) * map.at<float>(y0 + 1, x0) + fx * map.at<float>(y0 + 1, x0 + 1);
  return (1.0 - fy) * top + fy * bottom;
}

double TranslationFilter::relativeResponseAt(const cv::Point2d& p) const {
  if (last_.empty() || !(last_.peak_value > 0.0)) return 0.0;
  return last_.at(p) / last_.peak_value;
}

void TranslationFilter::update(const cv::Mat& bgr, const cv::Point2d& centre,
                               const cv::Size2d& size, const Params& params) {
  if (!initialised_ || !usable(bgr, centre, size)) return;
  std::vector<cv::Mat> f;
  if (!spectra(bgr, centre, size, &f)) return;
  train(f, params.translation_filter_rate);
  if (params.translation_filter_colour_weight > 0.0) trainColour(params.translation_filter_colour_rate);
}

}  // namespace sht
