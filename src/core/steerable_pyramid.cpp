#include "sht_tracker/steerable_pyramid.hpp"

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "work_pool.hpp"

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

// The packed CCS layout of an m×n real transform (cv::dft without DFT_COMPLEX_OUTPUT): the
// (Re, Im) pairs of columns u = 1 .. sit side by side in every row (slots 2u−1, 2u, up to
// column n − 2 for an even n, n − 1 for an odd one); the self-conjugate columns u = 0 and, for
// an even n, u = n/2 (slots 0 and n − 1) hold theirs down the column (rows 2v−1, 2v), with the
// real DC and, for an even m, the real Nyquist value (last row) alone.
int lastPairColumn(int n) { return n % 2 == 0 ? n - 2 : n - 1; }

// Calls pair(y_re, y_im, x) for the vertical pairs of the self-conjugate columns x and
// lone(y, x) for their lone real slots.
template <class Pair, class Lone>
void forEachColumnSlot(int m, int n, Pair pair, Lone lone) {
  const int last_pair_row = m % 2 == 0 ? m - 2 : m - 1;
  for (int x : {0, n - 1}) {
    if (x == n - 1 && n % 2 != 0) break;
    lone(0, x);
    for (int y = 1; y < last_pair_row; y += 2) pair(y, y + 1, x);
    if (m % 2 == 0) lone(m - 1, x);
  }
}

// Per-slot real factors of a real or purely imaginary CCS mask: the mask's value at the
// frequency of each slot, the same for both slots of a pair (the real part for a real mask,
// the imaginary part for an imaginary one, whose lone real slots are 0).
cv::Mat makeCcsFactors(const cv::Mat& ccs, bool imaginary) {
  cv::Mat factors(ccs.size(), CV_32F);
  const int pair_end = lastPairColumn(ccs.cols);
  for (int y = 0; y < ccs.rows; ++y) {
    const float* in = ccs.ptr<float>(y);
    float* out = factors.ptr<float>(y);
    for (int x = 1; x < pair_end; x += 2) out[x] = out[x + 1] = imaginary ? in[x + 1] : in[x];
  }
  forEachColumnSlot(
      ccs.rows, ccs.cols,
      [&](int y_re, int y_im, int x) {
        const float f = imaginary ? ccs.at<float>(y_im, x) : ccs.at<float>(y_re, x);
        factors.at<float>(y_re, x) = factors.at<float>(y_im, x) = f;
      },
      [&](int y, int x) { factors.at<float>(y, x) = imaginary ? 0.0f : ccs.at<float>(y, x); });
  return factors;
}

// product = spectrum ⊙ mask in the CCS layout, for a mask given by makeCcsFactors: a real mask
// scales every slot; an imaginary one i·f maps (x + iy) to (−f·y) + i(f·x). Cheaper than
// cv::mulSpectrums' general complex product, and exact for such masks.
void multiplyCcs(const cv::Mat& spectrum, const cv::Mat& factors, bool imaginary,
                 cv::Mat* product) {
  if (!imaginary) {
    cv::multiply(spectrum, factors, *product);
    return;
  }
  product->create(spectrum.size(), CV_32F);
  const int pair_end = lastPairColumn(spectrum.cols);
  for (int y = 0; y < spectrum.rows; ++y) {
    const float* __restrict in = spectrum.ptr<float>(y);
    const float* __restrict f = factors.ptr<float>(y);
    float* __restrict out = product->ptr<float>(y);
    for (int x = 1; x < pair_end; x += 2) {
      out[x] = -f[x] * in[x + 1];
      out[x + 1] = f[x + 1] * in[x];
    }
  }
  forEachColumnSlot(
      spectrum.rows, spectrum.cols,
      [&](int y_re, int y_im, int x) {
        product->at<float>(y_re, x) = -factors.at<float>(y_re, x) * spectrum.at<float>(y_im, x);
        product->at<float>(y_im, x) = factors.at<float>(y_im, x) * spectrum.at<float>(y_re, x);
      },
      [&](int y, int x) { product->at<float>(y, x) = 0.0f; });
}

// Copies the low frequencies of the CCS spectrum of an m×n image into the CCS layout of the
// smaller even grid `grid` (at most about half the image along each axis). The slots of the
// frequencies both grids hold sit at the same places: in every row the pairs of u = 1 ..
// grid.width/2 − 1, and down column 0 the DC and the pairs of v = 1 .. grid.height/2 − 1.
// Row y of the grid is the frequency v = y (y ≤ grid.height/2) or y − grid.height, read from
// the matching row of the image's spectrum. The grid's own Nyquist row and column
// (|v| = grid.height/2, u = grid.width/2) are left 0: every band of the level is zero there.
void cropSpectrum(const cv::Mat& ccs, cv::Mat* dst, cv::Size grid) {
  dst->create(grid, CV_32F);
  const int m = ccs.rows, gm = grid.height, gn = grid.width;
  for (int y = 0; y < gm; ++y) {
    const int v = y <= gm / 2 ? y : y - gm;
    const float* src = ccs.ptr<float>(v >= 0 ? v : v + m);
    float* out = dst->ptr<float>(y);
    std::memcpy(out + 1, src + 1, static_cast<size_t>(gn - 2) * sizeof(float));
    out[0] = y < gm - 1 ? ccs.at<float>(y, 0) : 0.0f;
    out[gn - 1] = 0.0f;
  }
  dst->row(gm / 2).colRange(1, gn - 1).setTo(0.0f);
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

// Throws std::invalid_argument for a pyramid build() cannot make.
void checkBuildArguments(cv::Size size, int scales, int orientations) {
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
}

// Scale j ≥ 1 lives in r < 2^−j, i.e. |frequency index| < n/2^(j+1): an even grid of
// 2·ceil(n/2^(j+1)) samples holds it exactly (its own Nyquist row is zero).
std::vector<cv::Size> levelSizes(cv::Size size, int scales) {
  std::vector<cv::Size> sizes(static_cast<size_t>(scales), size);
  for (int j = 1; j < scales; ++j) {
    const int div = 1 << (j + 1);
    sizes[static_cast<size_t>(j)] =
        cv::Size(2 * ((size.width + div - 1) / div), 2 * ((size.height + div - 1) / div));
  }
  return sizes;
}

// Per grid level: log2 radius, angle and alignment phase of every frequency, shared by the
// bands of that level (keeps build() at a few ms).
struct LevelGeometry {
  std::vector<double> log_radius, angle, phase_cos, phase_sin;
};

LevelGeometry levelGeometry(cv::Size size, cv::Size grid) {
  // Centre alignment of the cropped grid (see header): sample k sits at image coordinate
  // k·n/m + δ, δ = 0.5·n/m − 0.5, i.e. the spectrum is multiplied by e^{2πi·u·δ/n}.
  const double dx = 0.5 * size.width / grid.width - 0.5;
  const double dy = 0.5 * size.height / grid.height - 0.5;
  LevelGeometry g;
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
  return g;
}

// What the masks of one pyramid share: the band layout, α of the angular masks
// (Σ_k α² cos^(2(K−1))(θ − πk/K) = 1, Portilla & Simoncelli 2000), the rotation by (−i)^order
// that makes each oriented filter real in space, and the 1/N of the inverse transform.
struct MaskShape {
  int scales, orientations, nbands, order;
  double alpha, factor_cos, factor_sin, inv_n;
};

MaskShape maskShape(cv::Size size, int scales, int orientations) {
  MaskShape s;
  s.scales = scales;
  s.orientations = orientations;
  s.nbands = 2 + scales * orientations;
  s.order = orientations - 1;
  s.alpha = std::sqrt(std::pow(2.0, 2 * s.order) * factorial(s.order) * factorial(s.order) /
                      (orientations * factorial(2 * s.order)));
  const double order_phase = -0.5 * kPi * s.order;
  s.factor_cos = std::cos(order_phase);
  s.factor_sin = std::sin(order_phase);
  s.inv_n = 1.0 / (static_cast<double>(size.width) * size.height);
  return s;
}

// The complex frequency mask of band b (0: high-pass residual H0, last: low-pass residual, else
// oriented) on the grid of its level, whose geometry is g.
cv::Mat bandMask(const MaskShape& s, int b, cv::Size grid, const LevelGeometry& g) {
  const bool oriented = b > 0 && b < s.nbands - 1;
  const int scale = oriented ? (b - 1) / s.orientations : 0;
  const int orientation = oriented ? (b - 1) % s.orientations : 0;
  const double theta_k = kPi * orientation / s.orientations;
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
      } else if (b == s.nbands - 1) {
        radial = lowTransition(lr);  // L0 · Π_{i<J} L_i
        for (int j = 0; j < s.scales; ++j) radial *= lowTransition(lr + j + 1);
      } else {
        radial = lowTransition(lr);  // L0 · Π_{i<j} L_i · H_j
        for (int j = 0; j < scale; ++j) radial *= lowTransition(lr + j + 1);
        radial *= highTransition(lr + scale + 1);
        const double c = radial == 0.0 ? 0.0 : std::cos(g.angle[i] - theta_k);
        angular = s.alpha;
        for (int k = 0; k < s.order; ++k) angular *= c;  // α·cos^(K−1)(θ − θ_k)
        const double rotated_c = pc * s.factor_cos - ps * s.factor_sin;  // · (−i)^order
        ps = pc * s.factor_sin + ps * s.factor_cos;
        pc = rotated_c;
      }
      const double value = s.inv_n * radial * angular;
      row[ix] = cv::Vec2f(static_cast<float>(value * pc), static_cast<float>(value * ps));
    }
  }
  return mask;
}

}  // namespace

void SteerablePyramid::build(cv::Size size, int scales, int orientations) {
  checkBuildArguments(size, scales, orientations);
  size_ = size;
  scales_ = scales;
  orientations_ = orientations;
  level_sizes_ = levelSizes(size, scales);
  const int nbands = numBands();
  band_level_.assign(static_cast<size_t>(nbands), 0);
  for (int j = 0; j < scales; ++j) {
    for (int k = 0; k < orientations; ++k) band_level_[static_cast<size_t>(bandIndex(j, k))] = j;
  }
  band_level_[static_cast<size_t>(nbands - 1)] = scales - 1;  // low-pass residual: last grid

  const MaskShape shape = maskShape(size, scales, orientations);
  std::vector<LevelGeometry> geometry;
  for (const cv::Size& grid : level_sizes_) geometry.push_back(levelGeometry(size, grid));
  masks_.assign(static_cast<size_t>(nbands), cv::Mat());
  ccs_factors_.assign(static_cast<size_t>(nbands), cv::Mat());
  ccs_masks_.assign(static_cast<size_t>(nbands), cv::Mat());
  ccs_imaginary_.assign(static_cast<size_t>(nbands), false);
  for (int b = 0; b < nbands; ++b) {
    const int level = band_level_[static_cast<size_t>(b)];
    const cv::Mat mask = bandMask(shape, b, level_sizes_[static_cast<size_t>(level)],
                                  geometry[static_cast<size_t>(level)]);
    masks_[static_cast<size_t>(b)] = mask;
    // The same mask in the packed CCS layout of real transforms: the mask is Hermitian (its
    // spatial filter is real), so it is the CCS transform of that filter. Real transforms
    // halve the multiply and the inverse transform's work against the complex layout.
    cv::Mat kernel, ccs;
    cv::dft(mask, kernel, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
    cv::dft(kernel, ccs, 0);
    if (level == 0) {
      // The full grid has no alignment phase, so the mask is real (high-pass residual, or an
      // even angular order) or purely imaginary ((−i)^order with the order odd): one real
      // factor per frequency, which makeCcsFactors spreads over both slots of a (Re, Im) pair.
      const bool imaginary = b > 0 && b < nbands - 1 && shape.order % 2 == 1;
      ccs_imaginary_[static_cast<size_t>(b)] = imaginary;
      ccs_factors_[static_cast<size_t>(b)] = makeCcsFactors(ccs, imaginary);
    } else {
      ccs_masks_[static_cast<size_t>(b)] = ccs;  // the alignment phase makes it complex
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
                                 bool with_lowpass, detail::WorkPool* pool) {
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
  // One real forward transform (packed CCS layout); every band is filtered in that layout, the
  // coarser scales on crops of it, and comes back by a real inverse transform.
  cv::dft(image, spectrum_, 0);
  for (int j = 1; j < scales_; ++j) {
    cropSpectrum(spectrum_, &cropped_[static_cast<size_t>(j)],
                 level_sizes_[static_cast<size_t>(j)]);
  }
  // Each band from the shared spectrum into its own image: with a pool, the bands are dealt
  // to its threads by grid area (a level-0 band costs ~4 of level 1), each thread with its own
  // product buffers.
  auto band = [&](int b, std::vector<cv::Mat>& products) {
    const int level = band_level_[static_cast<size_t>(b)];
    cv::Mat& product = products[static_cast<size_t>(level)];
    if (level == 0) {
      multiplyCcs(spectrum_, ccs_factors_[static_cast<size_t>(b)],
                  ccs_imaginary_[static_cast<size_t>(b)], &product);
    } else {
      cv::mulSpectrums(cropped_[static_cast<size_t>(level)], ccs_masks_[static_cast<size_t>(b)],
                       product, 0);
    }
    // The masks carry the 1/N of the inverse transform, so no DFT_SCALE here.
    cv::dft(product, (*bands)[static_cast<size_t>(b)], cv::DFT_INVERSE | cv::DFT_REAL_OUTPUT);
  };
  if (!pool || pool->size() == 1) {
    for (int b = 0; b < count; ++b) band(b, products_);
    return;
  }
  std::vector<double> cost(static_cast<size_t>(count));
  for (int b = 0; b < count; ++b) cost[static_cast<size_t>(b)] = bandSize(b).area();
  const std::vector<std::vector<int>> lists = detail::balanceByCost(cost, pool->size());
  if (part_products_.size() + 1 < lists.size()) part_products_.resize(lists.size() - 1);
  for (std::vector<cv::Mat>& p : part_products_) p.resize(products_.size());
  pool->runParts(static_cast<int>(lists.size()), [&](int part, int, int) {
    std::vector<cv::Mat>& products =
        part == 0 ? products_ : part_products_[static_cast<size_t>(part - 1)];
    for (int b : lists[static_cast<size_t>(part)]) band(b, products);
  });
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
