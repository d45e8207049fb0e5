#include "sht_tracker/steerable_pyramid.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sht {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Signed frequency index of dft position i on a grid of m samples (0, 1, .., −2, −1).
int signedIndex(int i, int m) { return i < (m + 1) / 2 ? i : i - m; }

// Raised-cosine transitions in log2 radius (Portilla & Simoncelli 2000): H = 1 for l ≥ 0,
// 0 for l ≤ −1; L = sqrt(1 − H²).
double highTransition(double l) {
  if (l >= 0.0) return 1.0;
  if (l <= -1.0) return 0.0;
  return std::cos(-0.5 * kPi * l);
}
double lowTransition(double l) {
  if (l >= 0.0) return 0.0;
  if (l <= -1.0) return 1.0;
  return std::sin(-0.5 * kPi * l);
}

double factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}

// X[v][u] (0 ≤ u ≤ n/2, any v) read from the packed CCS spectrum OpenCV's real forward dft
// returns (the layout of cv::dft without DFT_COMPLEX_OUTPUT): column 0 (and, for an even
// width, the last column) holds the real transform along v of the self-conjugate columns u = 0
// and u = n/2, packed as DC, (Re, Im) pairs and, for an even height, the lone Nyquist value;
// every other column pair (2u−1, 2u) holds Re, Im of X[·][u]. The other half of the spectrum is
// the conjugate mirror X[v][u] = conj X[−v][−u].
cv::Vec2f ccsAt(const cv::Mat& ccs, int v, int u) {
  const int m = ccs.rows, n = ccs.cols;
  if (u == 0 || (n % 2 == 0 && u == n / 2)) {
    const int col = u == 0 ? 0 : n - 1;
    const bool mirrored = v > m / 2;
    if (mirrored) v = m - v;
    cv::Vec2f z;
    if (v == 0) {
      z = cv::Vec2f(ccs.at<float>(0, col), 0.0f);
    } else if (m % 2 == 0 && v == m / 2) {
      z = cv::Vec2f(ccs.at<float>(m - 1, col), 0.0f);
    } else {
      z = cv::Vec2f(ccs.at<float>(2 * v - 1, col), ccs.at<float>(2 * v, col));
    }
    if (mirrored) z[1] = -z[1];
    return z;
  }
  const float* row = ccs.ptr<float>(v);
  return cv::Vec2f(row[2 * u - 1], row[2 * u]);
}

// Copies the low frequencies of the CCS spectrum of a w×h image into the full (complex) dft
// layout of the smaller grid `dst` (non-negative and negative indices along each axis). The
// grid is at most half the image along each axis, so every u needed lies in the CCS half
// |u| < w/2; a negative u is read as the conjugate of (−v, −u).
void cropSpectrum(const cv::Mat& ccs, cv::Mat* dst, cv::Size grid) {
  dst->create(grid, CV_32FC2);
  const int m = ccs.rows;
  for (int iy = 0; iy < grid.height; ++iy) {
    const int v = signedIndex(iy, grid.height);
    const int vp = v < 0 ? v + m : v;            // row of (v, u ≥ 0)
    const int vn = v <= 0 ? -v : m - v;          // row of (−v, −u) for u < 0
    cv::Vec2f* out = dst->ptr<cv::Vec2f>(iy);
    for (int ix = 0; ix < grid.width; ++ix) {
      const int u = signedIndex(ix, grid.width);
      if (u >= 0) {
        out[ix] = ccsAt(ccs, vp, u);
      } else {
        const cv::Vec2f z = ccsAt(ccs, vn, -u);
        out[ix] = cv::Vec2f(z[0], -z[1]);
      }
    }
  }
}

// Adds a small-grid spectrum into the matching frequencies of the full spectrum `dst`.
void embedSpectrum(const cv::Mat& src, cv::Mat* dst) {
  const int px = (src.cols + 1) / 2, qx = src.cols - px;
  const int py = (src.rows + 1) / 2, qy = src.rows - py;
  const int w = dst->cols, h = dst->rows;
  auto add = [&](cv::Rect from, cv::Rect to) {
    if (from.area() == 0) return;
    cv::Mat target = (*dst)(to);
    cv::add(target, src(from), target);
  };
  add(cv::Rect(0, 0, px, py), cv::Rect(0, 0, px, py));
  add(cv::Rect(px, 0, qx, py), cv::Rect(w - qx, 0, qx, py));
  add(cv::Rect(0, py, px, qy), cv::Rect(0, h - qy, px, qy));
  add(cv::Rect(px, py, qx, qy), cv::Rect(w - qx, h - qy, qx, qy));
}

}  // namespace

void SteerablePyramid::build(cv::Size size, int scales, int orientations) {
  if (scales < 1 || scales > 6) {
    std::ostringstream os;
    os << "steerable pyramid: scales = " << scales << " is outside [1, 6]";
    throw std::invalid_argument(os.str());
  }
  if (orientations < 1 || orientations > 16) {
    std::ostringstream os;
    os << "steerable pyramid: orientations = " << orientations << " is outside [1, 16]";
    throw std::invalid_argument(os.str());
  }
  const int min_side = 1 << (scales + 1);
  if (size.width < min_side || size.height < min_side) {
    std::ostringstream os;
    os << "steerable pyramid: image size " << size.width << "x" << size.height
       << " is smaller than " << min_side << "x" << min_side << " needed for " << scales
       << " scales";
    throw std::invalid_argument(os.str());
  }
  size_ = size;
  scales_ = scales;
  orientations_ = orientations;

  // Scale j ≥ 1 lives in r < 2^−j, i.e. |frequency index| < n/2^(j+1): an even grid of
  // 2·ceil(n/2^(j+1)) samples holds it exactly (its own Nyquist row is zero).
  level_sizes_.assign(static_cast<size_t>(scales), size);
  for (int j = 1; j < scales; ++j) {
    const int div = 1 << (j + 1);
    level_sizes_[static_cast<size_t>(j)] =
        cv::Size(2 * ((size.width + div - 1) / div), 2 * ((size.height + div - 1) / div));
  }
  const int nbands = numBands();
  band_level_.assign(static_cast<size_t>(nbands), 0);
  for (int j = 0; j < scales; ++j) {
    for (int k = 0; k < orientations; ++k) band_level_[static_cast<size_t>(bandIndex(j, k))] = j;
  }
  band_level_[static_cast<size_t>(nbands - 1)] = scales - 1;  // low-pass residual: last grid

  // α of the angular masks: Σ_k α² cos^(2(K−1))(θ − πk/K) = 1 (Portilla & Simoncelli 2000).
  const int order = orientations - 1;
  const double alpha = std::sqrt(std::pow(2.0, 2 * order) * factorial(order) * factorial(order) /
                                 (orientations * factorial(2 * order)));
  // (−i)^order makes each oriented filter real in space.
  const double order_phase = -0.5 * kPi * order;
  const double inv_n = 1.0 / (static_cast<double>(size.width) * size.height);

  masks_.assign(static_cast<size_t>(nbands), cv::Mat());
  ccs_masks_.assign(static_cast<size_t>(nbands), cv::Mat());
  // Per grid level: log2 radius, angle and alignment phase of every frequency, shared by the
  // bands of that level (keeps build() at a few ms).
  struct LevelGeometry {
    std::vector<double> log_radius, angle, phase_cos, phase_sin;
  };
  std::vector<LevelGeometry> geometry(static_cast<size_t>(scales));
  for (int level = 0; level < scales; ++level) {
    const cv::Size grid = level_sizes_[static_cast<size_t>(level)];
    // Centre alignment of the cropped grid (see header): sample k sits at image coordinate
    // k·n/m + δ, δ = 0.5·n/m − 0.5, i.e. the spectrum is multiplied by e^{2πi·u·δ/n}.
    const double dx = 0.5 * size.width / grid.width - 0.5;
    const double dy = 0.5 * size.height / grid.height - 0.5;
    LevelGeometry& g = geometry[static_cast<size_t>(level)];
    const size_t count = static_cast<size_t>(grid.area());
    g.log_radius.resize(count);
    g.angle.resize(count);
    g.phase_cos.resize(count);
    g.phase_sin.resize(count);
    for (int iy = 0; iy < grid.height; ++iy) {
      const int v = signedIndex(iy, grid.height);
      const double fy = 2.0 * v / size.height;  // 1 = Nyquist
      for (int ix = 0; ix < grid.width; ++ix) {
        const int u = signedIndex(ix, grid.width);
        const double fx = 2.0 * u / size.width;
        const double r = std::sqrt(fx * fx + fy * fy);
        const size_t i = static_cast<size_t>(iy) * grid.width + ix;
        g.log_radius[i] = r > 0.0 ? std::log2(r) : -1e9;
        g.angle[i] = std::atan2(fy, fx);
        const double phase = 2.0 * kPi * (u * dx / size.width + v * dy / size.height);
        g.phase_cos[i] = std::cos(phase);
        g.phase_sin[i] = std::sin(phase);
      }
    }
  }
  const double factor_cos = std::cos(order_phase), factor_sin = std::sin(order_phase);
  for (int b = 0; b < nbands; ++b) {
    const int level = band_level_[static_cast<size_t>(b)];
    const cv::Size grid = level_sizes_[static_cast<size_t>(level)];
    const LevelGeometry& g = geometry[static_cast<size_t>(level)];
    const bool oriented = b > 0 && b < nbands - 1;
    const int scale = oriented ? (b - 1) / orientations : 0;
    const int orientation = oriented ? (b - 1) % orientations : 0;
    const double theta_k = kPi * orientation / orientations;
    cv::Mat mask(grid, CV_32FC2);
    for (int iy = 0; iy < grid.height; ++iy) {
      cv::Vec2f* row = mask.ptr<cv::Vec2f>(iy);
      for (int ix = 0; ix < grid.width; ++ix) {
        const size_t i = static_cast<size_t>(iy) * grid.width + ix;
        const double lr = g.log_radius[i];
        double radial;
        double angular = 1.0;
        double pc = g.phase_cos[i], ps = g.phase_sin[i];
        if (b == 0) {
          radial = highTransition(lr);  // H0
        } else if (b == nbands - 1) {
          radial = lowTransition(lr);  // L0 · Π_{i<J} L_i
          for (int j = 0; j < scales; ++j) radial *= lowTransition(lr + j + 1);
        } else {
          radial = lowTransition(lr);  // L0 · Π_{i<j} L_i · H_j
          for (int j = 0; j < scale; ++j) radial *= lowTransition(lr + j + 1);
          radial *= highTransition(lr + scale + 1);
          const double c = radial == 0.0 ? 0.0 : std::cos(g.angle[i] - theta_k);
          angular = alpha;
          for (int k = 0; k < order; ++k) angular *= c;  // α·cos^(K−1)(θ − θ_k)
          const double rotated_c = pc * factor_cos - ps * factor_sin;  // · (−i)^order
          ps = pc * factor_sin + ps * factor_cos;
          pc = rotated_c;
        }
        const double value = inv_n * radial * angular;
        row[ix] = cv::Vec2f(static_cast<float>(value * pc), static_cast<float>(value * ps));
      }
    }
    masks_[static_cast<size_t>(b)] = mask;
    if (level == 0) {
      // The same mask in the packed CCS layout of real transforms: the mask is Hermitian (its
      // spatial filter is real), so it is the CCS transform of that filter. Real transforms
      // halve the multiply and the inverse transform's work against the complex layout.
      cv::Mat kernel;
      cv::dft(mask, kernel, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
      cv::dft(kernel, ccs_masks_[static_cast<size_t>(b)], 0);
    }
  }
  cropped_.assign(static_cast<size_t>(scales), cv::Mat());
  products_.assign(static_cast<size_t>(scales), cv::Mat());
}

cv::Size SteerablePyramid::bandSize(int band) const {
  if (band < 0 || band >= static_cast<int>(band_level_.size())) return cv::Size();
  return level_sizes_[static_cast<size_t>(band_level_[static_cast<size_t>(band)])];
}

void SteerablePyramid::decompose(const cv::Mat& image, std::vector<cv::Mat>* bands,
                                 bool with_lowpass) {
  if (masks_.empty()) throw std::invalid_argument("steerable pyramid: build() was not called");
  if (image.type() != CV_32FC1 || image.size() != size_) {
    std::ostringstream os;
    os << "steerable pyramid: input " << image.cols << "x" << image.rows << " type " << image.type()
       << " does not match the built " << size_.width << "x" << size_.height << " CV_32FC1";
    throw std::invalid_argument(os.str());
  }
  const int nbands = numBands();
  const int count = with_lowpass ? nbands : nbands - 1;
  bands->resize(static_cast<size_t>(count));
  // One real forward transform (packed CCS layout); the bands of the full grid are filtered in
  // that layout, the coarser scales on complex crops of it.
  cv::dft(image, spectrum_, 0);
  for (int j = 1; j < scales_; ++j) {
    cropSpectrum(spectrum_, &cropped_[static_cast<size_t>(j)],
                 level_sizes_[static_cast<size_t>(j)]);
  }
  for (int b = 0; b < count; ++b) {
    const int level = band_level_[static_cast<size_t>(b)];
    cv::Mat& product = products_[static_cast<size_t>(level)];
    if (level == 0) {
      cv::mulSpectrums(spectrum_, ccs_masks_[static_cast<size_t>(b)], product, 0);
    } else {
      cv::mulSpectrums(cropped_[static_cast<size_t>(level)], masks_[static_cast<size_t>(b)],
                       product, 0);
    }
    // The masks carry the 1/N of the inverse transform, so no DFT_SCALE here.
    cv::dft(product, (*bands)[static_cast<size_t>(b)], cv::DFT_INVERSE | cv::DFT_REAL_OUTPUT);
  }
}

cv::Mat SteerablePyramid::reconstruct(const std::vector<cv::Mat>& bands) const {
  if (masks_.empty()) throw std::invalid_argument("steerable pyramid: build() was not called");
  const double n = static_cast<double>(size_.width) * size_.height;
  cv::Mat sum = cv::Mat::zeros(size_, CV_32FC2);
  cv::Mat spectrum, filtered;
  const int count = std::min<int>(static_cast<int>(bands.size()), numBands());
  for (int b = 0; b < count; ++b) {
    const cv::Mat& band = bands[static_cast<size_t>(b)];
    if (band.empty()) continue;
    const cv::Size grid = bandSize(b);
    if (band.size() != grid || band.type() != CV_32FC1) {
      std::ostringstream os;
      os << "steerable pyramid: band " << b << " is " << band.cols << "x" << band.rows << " type "
         << band.type() << ", expected " << grid.width << "x" << grid.height << " CV_32FC1";
      throw std::invalid_argument(os.str());
    }
    cv::dft(band, spectrum, cv::DFT_COMPLEX_OUTPUT);
    // X̂ = Σ_b conj(M_b)·N²/m·DFT_m(band_b): the band spectrum was X·M_b on a grid of m samples.
    cv::mulSpectrums(spectrum, masks_[static_cast<size_t>(b)], filtered, 0, true);
    filtered *= n * n / (static_cast<double>(grid.width) * grid.height);
    embedSpectrum(filtered, &sum);
  }
  cv::Mat image;
  cv::dft(sum, image, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  return image;
}

}  // namespace sht
