#include "sht_tracker/saliency.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "sht_tracker/warp.hpp"

#include "work_pool.hpp"

namespace sht {
namespace {

constexpr int kScales = 3;  // steerable pyramid: 3 scales × 4 orientations (paper §III-A)
constexpr int kOrientations = 4;
constexpr int kNumSubbands = 1 + kScales * kOrientations;  // + high-pass residual = 13
// Blur of |band| (Judd et al. 2009: local energy), σ in pixels of the band's own grid, i.e.
// proportional to the band's wavelength (1, 2, 4 image pixels for scales 0, 1, 2); it removes
// the rectification ripple at twice the band frequency. Measured with the ground-truth oracle
// (weights learnt on frame 1 only, prior at the previous true centre, 7 OTB sequences, 2300
// frames; share of frames whose largest region hits the target box), binarisation δb 0.3 / 0.5:
// σ = 0.5: 92.1% / 79.2%; σ = 1: 89.9% / 85.7%; σ = 2: 85.6% (δb 0.3). σ = 1 is the robust one.
constexpr double kBandBlurSigma = 1.0;
const cv::Size kBandBlurKernel(5, 5);

// Skin colour F_SK: the single Gaussian in normalised chromaticity (r/(r+g+b), g/(r+g+b)) of
// Walther & Koch, "Attention in hierarchical models of object recognition", Progress in Brain
// Research 165, 2007, and D. Walther, PhD thesis, Caltech 2006, appendix A.4 (statistics of
// 3947 faces in 1153 web images; the model the SaliencyToolbox of the Itti-Koch saliency
// family uses for its skin channel): means 0.434904, 0.301983; standard deviations 0.053375,
// 0.024349; correlation 0.5852. Written here as the unnormalised bivariate normal
// exp(−½·zᵀΣ⁻¹z) (its peak is 1).
constexpr double kSkinMeanR = 0.434904;
constexpr double kSkinMeanG = 0.301983;
constexpr double kSkinSigmaR = 0.053375;
constexpr double kSkinSigmaG = 0.024349;
constexpr double kSkinRho = 0.5852;
// Below this r+g+b (of 3) the chromaticity is undefined: likelihood 0 (the exponent floor).
constexpr float kSkinMinSum = 1e-3f;
constexpr float kSkinExponentFloor = -80.0f;

using Clock = std::chrono::steady_clock;
// Milliseconds since t, and t moved to now (consecutive step timings).
double lap(Clock::time_point* t) {
  const Clock::time_point now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - *t).count();
  *t = now;
  return ms;
}

// Rows of the feature matrix a regression chunk holds in double precision.
constexpr int kGramChunk = 4096;

// F_R, F_G, F_B, F_Y, F_I and the F_SK exponent of n pixels from their B, G, R planes. A free
// function of restrict-qualified arrays with a branch-free body, so the compiler vectorises it
// (the seven arrays are distinct; as a member function with the interleaved row it stayed
// scalar).
void colourMapsFromPlanes(const uchar* __restrict p_b, const uchar* __restrict p_g,
                          const uchar* __restrict p_r, int n, float* __restrict o_r,
                          float* __restrict o_g, float* __restrict o_b, float* __restrict o_y,
                          float* __restrict o_i, float* __restrict o_sk) {
  const float inv_sr = static_cast<float>(1.0 / kSkinSigmaR);
  const float inv_sg = static_cast<float>(1.0 / kSkinSigmaG);
  const float rho2 = static_cast<float>(2.0 * kSkinRho);
  const float inv_two_det = static_cast<float>(1.0 / (2.0 * (1.0 - kSkinRho * kSkinRho)));
  const float mean_r = static_cast<float>(kSkinMeanR);
  const float mean_g = static_cast<float>(kSkinMeanG);
  for (int i = 0; i < n; ++i) {
    const float b = p_b[i] * (1.0f / 255.0f);
    const float g = p_g[i] * (1.0f / 255.0f);
    const float r = p_r[i] * (1.0f / 255.0f);
    // Broadly tuned colour channels and intensity (Itti et al. 1998; paper eq. (1)).
    o_r[i] = r - 0.5f * (g + b);
    o_g[i] = g - 0.5f * (r + b);
    o_b[i] = b - 0.5f * (r + g);
    o_y[i] = 0.5f * (r + g) - 0.5f * std::abs(r - g) - b;
    const float sum = r + g + b;
    o_i[i] = sum * (1.0f / 3.0f);
    // F_SK exponent −½ zᵀΣ⁻¹z (the floor below kSkinMinSum); exponentiated by the caller.
    const float inv_sum = 1.0f / std::max(sum, kSkinMinSum);
    const float zr = (r * inv_sum - mean_r) * inv_sr;
    const float zg = (g * inv_sum - mean_g) * inv_sg;
    const float exponent =
        std::max(kSkinExponentFloor, -(zr * zr + zg * zg - rho2 * zr * zg) * inv_two_det);
    o_sk[i] = sum > kSkinMinSum ? exponent : kSkinExponentFloor;
  }
}

}  // namespace

void SaliencySearch::prepare(int side) {
  if (side_ == side && pyramid_.size() == cv::Size(side, side) &&
      features_.rows() == static_cast<Eigen::Index>(side) * side) {
    return;
  }
  pyramid_.build(cv::Size(side, side), kScales, kOrientations);
  side_ = side;
  features_.setZero(static_cast<Eigen::Index>(side) * side, kNumMaps);
}

void SaliencySearch::computeFeatures(const cv::Mat& frame, const Params& params,
                                     detail::WorkPool* pool) {
  if (frame.empty() || frame.dims != 2) {
    throw std::invalid_argument("saliency: empty frame or not a 2-D image");
  }
  const int depth = frame.depth();
  const int channels = frame.channels();
  if ((depth != CV_8U && depth != CV_16U) || (channels != 1 && channels != 3 && channels != 4)) {
    std::ostringstream os;
    os << "saliency: frame type " << frame.type()
       << " is not supported (8- or 16-bit, 1, 3 or 4 channels)";
    throw std::invalid_argument(os.str());
  }
  borrowed_ = nullptr;
  gram_valid_ = false;
  prepare(params.saliency_size);
  const cv::Size map_size(side_, side_);
  const bool colour = channels != 1;
  Clock::time_point t = Clock::now();

  // The frame is warped to side² (paper: 200×200, aspect not kept). Bilinear: INTER_AREA
  // would average every covered pixel (less aliasing in the finest subbands) but costs 0.67 ms
  // on a 640×360 frame against 0.06 ms, a fifth of the whole global-search budget, and did not
  // help: the ground-truth oracle (see kBandBlurSigma) hit 89.3% with INTER_AREA, 90.1% with
  // bilinear.
  cv::resize(frame, small_, map_size, 0, 0, cv::INTER_LINEAR);
  if (depth == CV_16U) small_.convertTo(small_, CV_8U, 1.0 / 257.0);
  if (channels == 4) {
    cv::cvtColor(small_, small_bgr_, cv::COLOR_BGRA2BGR);
  } else if (colour) {
    small_bgr_ = small_;
  }
  if (colour) {
    cv::cvtColor(small_bgr_, grey8_, cv::COLOR_BGR2GRAY);
  } else {
    grey8_ = small_;
  }
  grey8_.convertTo(grey_, CV_32F, 1.0 / 255.0);
  timings_.resize = lap(&t);

  pyramid_.decompose(grey_, &bands_, /*with_lowpass=*/false, pool);
  timings_.pyramid = lap(&t);
  computeSubbandMaps(pool);
  timings_.band_maps = lap(&t);
  computeColourMaps(colour ? small_bgr_ : grey8_, colour);
  timings_.colour = lap(&t);
}

void SaliencySearch::computeSubbandMaps(detail::WorkPool* pool) {
  // F_SP1..13: high-pass residual and 4 orientations × 3 scales (bands_, from decompose); the
  // low-pass residual is dropped (paper §III-A, after Judd et al. 2009). Each map from its own
  // band into its own column: with a pool, contiguous chunks of bands on its threads.
  if (pool && pool->size() > 1) {
    pool->run(kNumSubbands, [&](int begin, int end) { subbandMaps(begin, end); });
  } else {
    subbandMaps(0, kNumSubbands);
  }
}

void SaliencySearch::subbandMaps(int begin, int end) {
  const cv::Size map_size(side_, side_);
  for (int b = begin; b < end; ++b) {
    cv::Mat& band = bands_[static_cast<size_t>(b)];
    cv::Mat map(map_size, CV_32F, features_.col(b).data());
    cv::absdiff(band, cv::Scalar::all(0.0), band);  // |band|
    // Judd et al. then divide by the map's mean; both normalisations below are invariant to a
    // positive scale, so that division would change nothing and is left out.
    if (band.size() == map_size) {
      cv::GaussianBlur(band, map, kBandBlurKernel, kBandBlurSigma, kBandBlurSigma);
    } else {
      cv::GaussianBlur(band, band, kBandBlurKernel, kBandBlurSigma, kBandBlurSigma);
      // The pyramid's cropped grids are centre-aligned like cv::resize (steerable_pyramid.hpp).
      cv::resize(band, map, map_size, 0, 0, cv::INTER_LINEAR);
    }
    normaliseMap(b);
  }
}

void SaliencySearch::computeColourMaps(const cv::Mat& small, bool colour) {
  float* f_r = features_.col(kFirstColourMap).data();
  float* f_g = features_.col(kFirstColourMap + 1).data();
  float* f_b = features_.col(kFirstColourMap + 2).data();
  float* f_y = features_.col(kFirstColourMap + 3).data();
  float* f_i = features_.col(kIntensityMap).data();
  float* f_sk = features_.col(kSkinMap).data();
  const int n = side_ * side_;
  if (!colour) {
    // Grey frame: r = g = b, so F_R, F_G, F_B, F_Y are 0 by their definitions; F_SK is set to 0
    // (a grey pixel carries no skin evidence); F_I is the grey level.
    std::fill(f_r, f_r + n, 0.0f);
    std::fill(f_g, f_g + n, 0.0f);
    std::fill(f_b, f_b + n, 0.0f);
    std::fill(f_y, f_y + n, 0.0f);
    std::fill(f_sk, f_sk + n, 0.0f);
    for (int y = 0; y < side_; ++y) {
      const uchar* row = small.ptr<uchar>(y);
      for (int x = 0; x < side_; ++x) f_i[y * side_ + x] = row[x] * (1.0f / 255.0f);
    }
    for (int k = kFirstColourMap; k < kNumMaps; ++k) normaliseMap(k);
    return;
  }
  // The planes apart (cv::split), so the per-pixel loop reads three plain arrays and
  // vectorises (interleaved BGR loads kept it scalar).
  cv::split(small, planes_);
  colourMapsFromPlanes(planes_[0].ptr<uchar>(), planes_[1].ptr<uchar>(), planes_[2].ptr<uchar>(),
                       n, f_r, f_g, f_b, f_y, f_i, f_sk);
  cv::Mat skin(side_, side_, CV_32F, f_sk);
  cv::exp(skin, skin);
  for (int k = kFirstColourMap; k < kNumMaps; ++k) normaliseMap(k);
}

void SaliencySearch::normaliseMap(int k) {
  // Every map is normalised the same way so that the weights compare across maps. Default
  // z-score; measured with the ground-truth oracle (see kBandBlurSigma, δb = 0.5): largest
  // region on target in 85.7% of frames with z-score against 75.2% with [0, 1] min-max when
  // the weights are learnt on frame 1 only (98.2% both when re-learnt every frame). Z-scored
  // maps are zero-mean, which makes the paper's bias-free regression exactly the
  // same as one with an unpenalised constant column (the constant is orthogonal to every map),
  // so no bias column is needed. A constant map (e.g. colour maps of a grey frame) becomes 0.
  // Called right after the map is written, while its 160 kB are still in cache.
  const float n = static_cast<float>(features_.rows());
  auto map = features_.col(k).array();
  if (normalisation_ == MapNormalisation::kZScore) {
    const float mean = map.sum() / n;
    const float stddev = std::sqrt((map - mean).square().sum() / n);
    if (stddev > 1e-12f * (1.0f + std::abs(mean))) {
      map = (map - mean) * (1.0f / stddev);
    } else {
      map.setZero();
    }
  } else {
    const float lo = map.minCoeff(), hi = map.maxCoeff();
    if (hi - lo > 1e-12f * (1.0f + std::abs(hi))) {
      map = (map - lo) * (1.0f / (hi - lo));
    } else {
      map.setZero();
    }
  }
}

cv::Point2d SaliencySearch::imageToMap(cv::Point2d p, cv::Size frame_size) const {
  return cv::Point2d((p.x + 0.5) * mapSide() / frame_size.width - 0.5,
                     (p.y + 0.5) * mapSide() / frame_size.height - 0.5);
}

cv::Point2d SaliencySearch::mapToImage(cv::Point2d p, cv::Size frame_size) const {
  return cv::Point2d((p.x + 0.5) * frame_size.width / mapSide() - 0.5,
                     (p.y + 0.5) * frame_size.height / mapSide() - 0.5);
}

void SaliencySearch::learnWeights(const AffineState& target, int template_size, cv::Size frame_size,
                                  const Params& params) {
  if (template_size <= 0 || frame_size.width <= 0 || frame_size.height <= 0) {
    std::ostringstream os;
    os << "saliency: learnWeights needs a positive template size and frame size, got "
       << template_size << " and " << frame_size.width << "x" << frame_size.height;
    throw std::invalid_argument(os.str());
  }
  if (mapSide() <= 0 || maps().rows() != static_cast<Eigen::Index>(mapSide()) * mapSide()) return;

  // X_b* (paper eq. before (wS)): 1 at the map pixels whose centre lies in the warped template
  // quadrilateral, mapped into map coordinates (an affine map of the image), 0 elsewhere.
  const std::array<cv::Point2d, 4> corners = stateCorners(target, template_size);
  std::array<cv::Point2d, 4> q;
  double min_x = 1e300, max_x = -1e300, min_y = 1e300, max_y = -1e300;
  for (int k = 0; k < 4; ++k) {
    q[static_cast<size_t>(k)] = imageToMap(corners[static_cast<size_t>(k)], frame_size);
    min_x = std::min(min_x, q[static_cast<size_t>(k)].x);
    max_x = std::max(max_x, q[static_cast<size_t>(k)].x);
    min_y = std::min(min_y, q[static_cast<size_t>(k)].y);
    max_y = std::max(max_y, q[static_cast<size_t>(k)].y);
  }
  if (!(std::isfinite(min_x) && std::isfinite(max_x) && std::isfinite(min_y) &&
        std::isfinite(max_y))) {
    return;
  }
  // Orientation of the quadrilateral, so that "inside" is the same side of every edge.
  double area2 = 0.0;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d& a = q[static_cast<size_t>(k)];
    const cv::Point2d& b = q[static_cast<size_t>((k + 1) % 4)];
    area2 += a.x * b.y - b.x * a.y;
  }
  if (area2 == 0.0) return;
  const double sign = area2 > 0.0 ? 1.0 : -1.0;
  const int x0 = std::max(0, static_cast<int>(std::ceil(min_x)));
  const int x1 = std::min(mapSide() - 1, static_cast<int>(std::floor(max_x)));
  const int y0 = std::max(0, static_cast<int>(std::ceil(min_y)));
  const int y1 = std::min(mapSide() - 1, static_cast<int>(std::floor(max_y)));
  Eigen::VectorXf x_target = Eigen::VectorXf::Zero(maps().rows());
  int inside = 0;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      bool in = true;
      for (int k = 0; k < 4 && in; ++k) {
        const cv::Point2d& a = q[static_cast<size_t>(k)];
        const cv::Point2d& b = q[static_cast<size_t>((k + 1) % 4)];
        const double cross = (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
        in = sign * cross >= 0.0;
      }
      if (in) {
        x_target(y * mapSide() + x) = 1.0f;
        ++inside;
      }
    }
  }
  if (inside == 0) return;  // box smaller than a map pixel or outside: keep the old weights
  learnWeightsFromTarget(x_target, params.saliency_lambda);
}

void SaliencySearch::learnWeightsFromTarget(const Eigen::VectorXf& target, double lambda) {
  if (target.size() != maps().rows() || maps().rows() == 0) {
    std::ostringstream os;
    os << "saliency: regression target has " << target.size() << " values, the maps have "
       << maps().rows() << " pixels";
    throw std::invalid_argument(os.str());
  }
  if (!(lambda >= 0.0)) {
    std::ostringstream os;
    os << "saliency: ridge weight " << lambda << " must be >= 0";
    throw std::invalid_argument(os.str());
  }
  // eq. (wsupdate): w_S = (FᵀF + λS I)⁻¹ FᵀX_b*. The Gram matrix is accumulated in double
  // (chunk by chunk): F_R + F_G + F_B ≡ 0 makes FᵀF singular, and in float the rounding of
  // 40000-term sums (~0.1) would compete with λS = 0.05 along that direction.
  const int cols = static_cast<int>(maps().cols());
  const Eigen::Index rows = maps().rows();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(cols);
  Eigen::MatrixXd chunk(kGramChunk, cols);
  for (Eigen::Index start = 0; start < rows; start += kGramChunk) {
    const Eigen::Index len = std::min<Eigen::Index>(kGramChunk, rows - start);
    chunk.topRows(len) = maps().middleRows(start, len).cast<double>();
    rhs.noalias() += chunk.topRows(len).transpose() * target.segment(start, len).cast<double>();
  }
  Eigen::MatrixXd gram = borrowed_ ? borrowed_->gram() : this->gram();
  gram.diagonal().array() += lambda;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(gram);
  if (ldlt.info() != Eigen::Success) return;
  const Eigen::VectorXd w = ldlt.solve(rhs);
  if (!w.allFinite()) return;
  weights_ = w.cast<float>();
  has_weights_ = true;
}

void SaliencySearch::fillDistancePrior(cv::Mat* prior, cv::Point2d centre, double delta_s) {
  const int w = prior->cols, h = prior->rows;
  // The farthest pixel from any point is one of the four corners.
  double max_dis = 0.0;
  for (const cv::Point2d corner : {cv::Point2d(0, 0), cv::Point2d(w - 1, 0), cv::Point2d(0, h - 1),
                                   cv::Point2d(w - 1, h - 1)}) {
    max_dis = std::max(max_dis, std::hypot(corner.x - centre.x, corner.y - centre.y));
  }
  if (!(max_dis > 0.0) || !std::isfinite(max_dis)) {
    prior->setTo(1.0f);
    return;
  }
  // C = exp(−δs·Dis/maxDis): decreasing with distance and stronger for a larger δs, as the
  // paper's text and Remark 1 require (its printed eq. (tarpen) would amplify far pixels).
  const float scale = static_cast<float>(-delta_s / max_dis);
  const float cx = static_cast<float>(centre.x), cy = static_cast<float>(centre.y);
  for (int y = 0; y < h; ++y) {
    float* row = prior->ptr<float>(y);
    const float dy2 = (y - cy) * (y - cy);
    for (int x = 0; x < w; ++x) {
      const float dx = x - cx;
      row[x] = scale * std::sqrt(dx * dx + dy2);
    }
  }
  cv::exp(*prior, *prior);
}

cv::Mat SaliencySearch::distancePrior(cv::Size map_size, cv::Point2d centre, double delta_s) {
  cv::Mat prior(map_size, CV_32F);
  if (!prior.empty()) fillDistancePrior(&prior, centre, delta_s);
  return prior;
}

int SaliencySearch::labelRegions(cv::Point2d centre, const Params& params, cv::Mat* saliency,
                                 cv::Mat* binary, std::chrono::steady_clock::time_point* t) {
  const cv::Size map_size(mapSide(), mapSide());
  const Eigen::Index n = static_cast<Eigen::Index>(mapSide()) * mapSide();
  saliency->create(map_size, CV_32F);
  // eq. (salp): S' = Σ_i w_Si F_i.
  Eigen::Map<Eigen::VectorXf>(saliency->ptr<float>(), n).noalias() = maps() * weights_;
  // S^c = C(p_c) ⊙ S'.
  prior_.create(map_size, CV_32F);
  fillDistancePrior(&prior_, centre, params.distance_penalty);
  cv::multiply(*saliency, prior_, *saliency);
  if (t != nullptr) timings_.weighted = lap(t);
  double max_value = 0.0;
  cv::minMaxLoc(*saliency, nullptr, &max_value);
  binary->create(map_size, CV_8U);
  if (!(max_value > 0.0)) {
    binary->setTo(0);
    return 0;
  }
  // S_map: binarisation with δb relative to the map's maximum.
  cv::compare(*saliency, params.binarize_threshold * max_value, *binary, cv::CMP_GE);
  // Connected areas Ω_c (8-connected); C_c = their centroids.
  return cv::connectedComponentsWithStats(*binary, labels_, stats_, centroids_, 8, CV_32S);
}

std::vector<cv::Point2d> SaliencySearch::findCandidates(const AffineState& last,
                                                        cv::Size frame_size, const Params& params) {
  std::vector<cv::Point2d> centres;
  const Eigen::Index n = static_cast<Eigen::Index>(mapSide()) * mapSide();
  if (!has_weights_ || mapSide() <= 0 || maps().rows() != n || frame_size.width <= 0 ||
      frame_size.height <= 0) {
    saliency_map_.release();
    binary_map_.release();
    return centres;
  }
  Clock::time_point t = Clock::now();
  const int labels = labelRegions(imageToMap(cv::Point2d(last.cx, last.cy), frame_size), params,
                                  &saliency_map_, &binary_map_, &t);
  std::vector<int> kept;
  for (int l = 1; l < labels; ++l) {
    if (stats_.at<int>(l, cv::CC_STAT_AREA) >= params.min_region_area) kept.push_back(l);
  }
  // Largest first; labels are numbered in raster order, so ties go to the top-most region.
  std::stable_sort(kept.begin(), kept.end(), [&](int a, int b) {
    return stats_.at<int>(a, cv::CC_STAT_AREA) > stats_.at<int>(b, cv::CC_STAT_AREA);
  });
  if (static_cast<int>(kept.size()) > params.max_candidates) {
    kept.resize(static_cast<size_t>(std::max(0, params.max_candidates)));
  }
  for (int l : kept) {
    centres.push_back(mapToImage(
        cv::Point2d(centroids_.at<double>(l, 0), centroids_.at<double>(l, 1)), frame_size));
  }
  timings_.regions = lap(&t);
  return centres;
}

void SaliencySearch::setFeatures(const Eigen::MatrixXf& features, int side) {
  if (side <= 0 || features.rows() != static_cast<Eigen::Index>(side) * side ||
      features.cols() != kNumMaps) {
    std::ostringstream os;
    os << "saliency: features of " << features.rows() << "x" << features.cols()
       << " do not match side " << side << " (expected side² x " << kNumMaps << ")";
    throw std::invalid_argument(os.str());
  }
  borrowed_ = nullptr;
  gram_valid_ = false;
  features_ = features;
  side_ = side;
}

const Eigen::MatrixXd& SaliencySearch::gram() const {
  if (gram_valid_) return gram_;
  // FᵀF does not depend on the target: once per frame's maps, for every target that borrows
  // them; in double, chunk by chunk (why: learnWeightsFromTarget).
  const int cols = static_cast<int>(features_.cols());
  const Eigen::Index rows = features_.rows();
  gram_ = Eigen::MatrixXd::Zero(cols, cols);
  Eigen::MatrixXd chunk(kGramChunk, cols);
  for (Eigen::Index start = 0; start < rows; start += kGramChunk) {
    const Eigen::Index len = std::min<Eigen::Index>(kGramChunk, rows - start);
    chunk.topRows(len) = features_.middleRows(start, len).cast<double>();
    gram_.selfadjointView<Eigen::Lower>().rankUpdate(chunk.topRows(len).transpose());
  }
  gram_ = gram_.selfadjointView<Eigen::Lower>();
  gram_valid_ = true;
  return gram_;
}

void SaliencySearch::borrowFeatures(const SaliencySearch* source) {
  borrowed_ = source;
  if (source) timings_.resize = timings_.pyramid = timings_.band_maps = timings_.colour = 0.0;
}

void SaliencySearch::reset() {
  borrowed_ = nullptr;
  gram_valid_ = false;
  weights_.setZero(kNumMaps);
  has_weights_ = false;
  if (features_.size() > 0) features_.setZero();
  saliency_map_.release();
  binary_map_.release();
}

void SaliencySearch::setWeights(const Eigen::VectorXf& weights) {
  if (weights.size() != kNumMaps) {
    std::ostringstream os;
    os << "saliency: " << weights.size() << " weights given, expected " << kNumMaps;
    throw std::invalid_argument(os.str());
  }
  weights_ = weights;
  has_weights_ = true;
}

}  // namespace sht
