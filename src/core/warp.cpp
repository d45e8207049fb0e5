#include "sht_tracker/warp.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

namespace sht {
namespace {

constexpr double kPi = 3.14159265358979323846;

cv::Matx22d rot(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return cv::Matx22d(c, -s, s, c);
}

double wrapAngle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

// Builds the remap grid of all states: map is (T·n) rows × T columns, CV_32FC2.
// Sampling grid of states[0..count): patch k occupies rows [k·side, (k+1)·side).
void buildMap(const AffineState* states, int count, int side, cv::Mat* map) {
  map->create(side * count, side, CV_32FC2);
  const double half = (side - 1) / 2.0;
  for (int k = 0; k < count; ++k) {
    const cv::Matx23d m = stateToMatrix(states[k]);
    for (int i = 0; i < side; ++i) {
      cv::Vec2f* out = map->ptr<cv::Vec2f>(k * side + i);
      const double v = i - half;
      const double bx = m(0, 1) * v + m(0, 2);
      const double by = m(1, 1) * v + m(1, 2);
      for (int j = 0; j < side; ++j) {
        const double u = j - half;
        out[j][0] = static_cast<float>(m(0, 0) * u + bx);
        out[j][1] = static_cast<float>(m(1, 0) * u + by);
      }
    }
  }
}

// Remaps every state's side × side patch of `src` into rows [k·side, (k+1)·side) of `out`, which
// the caller has allocated (side·n rows, side columns, the output type): its data never moves.
// cv::remap takes images of fewer than SHRT_MAX rows, so the states go in batches below that.
void remapBatched(const cv::Mat& src, const std::vector<AffineState>& states, int side,
                  int border, const cv::Scalar& border_value, cv::Mat* map, cv::Mat* out) {
  const int n = static_cast<int>(states.size());
  const int per_batch = std::max(1, (SHRT_MAX - 1) / side);
  for (int start = 0; start < n; start += per_batch) {
    const int count = std::min(per_batch, n - start);
    buildMap(states.data() + start, count, side, map);
    cv::Mat rows = out->rowRange(start * side, (start + count) * side);
    const uchar* data = rows.data;
    cv::remap(src, rows, *map, cv::noArray(), cv::INTER_LINEAR, border, border_value);
    CV_Assert(rows.data == data);
  }
}

}  // namespace

const char* toString(TrackStatus status) {
  switch (status) {
    case TrackStatus::kNoTarget: return "no_target";
    case TrackStatus::kTracking: return "tracking";
    case TrackStatus::kLowConfidence: return "low_confidence";
    case TrackStatus::kLost: return "lost";
  }
  return "unknown";
}

const char* toString(SearchCase search_case) {
  switch (search_case) {
    case SearchCase::kLocalOnly: return "local_only";
    case SearchCase::kAcceptCandidate: return "accept_candidate";
    case SearchCase::kLocalAtCandidate: return "local_at_candidate";
    case SearchCase::kLocalAtLast: return "local_at_last";
  }
  return "unknown";
}

cv::Matx23d stateToMatrix(const AffineState& st) {
  // A = s·R(θ)·R(−φ)·diag(1, a)·R(φ)
  const cv::Matx22d a = st.scale * rot(st.rotation) * rot(-st.skew) *
                        cv::Matx22d(1.0, 0.0, 0.0, st.aspect) * rot(st.skew);
  return cv::Matx23d(a(0, 0), a(0, 1), st.cx, a(1, 0), a(1, 1), st.cy);
}

bool matrixToState(const cv::Matx23d& m, AffineState* st) {
  Eigen::Matrix2d a;
  a << m(0, 0), m(0, 1), m(1, 0), m(1, 1);
  if (!a.allFinite() || a.determinant() <= 1e-12) return false;
  // AᵀA = R(−φ)·s²·diag(1, a²)·R(φ): its eigenvectors give φ, its eigenvalues s² and s²a².
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(a.transpose() * a);
  if (eig.info() != Eigen::Success) return false;
  double phi = 0.0, s2 = 0.0, s2a2 = 0.0;
  bool found = false;
  for (int k = 0; k < 2 && !found; ++k) {
    // Column k of R(−φ) is the eigenvector of eigenvalue s² (k = 0) — try either eigenvector as
    // the "width" axis and keep the one whose φ falls in (−π/4, π/4].
    const Eigen::Vector2d v = eig.eigenvectors().col(k);
    double cand = std::atan2(-v.y(), v.x());  // R(−φ)·e1 = (cos φ, −sin φ)
    // An eigenvector is defined up to sign: fold φ into (−π/2, π/2].
    while (cand > kPi / 2) cand -= kPi;
    while (cand <= -kPi / 2) cand += kPi;
    if (cand > -kPi / 4 - 1e-12 && cand <= kPi / 4 + 1e-12) {
      phi = cand;
      s2 = eig.eigenvalues()(k);
      s2a2 = eig.eigenvalues()(1 - k);
      found = true;
    }
  }
  if (!found || s2 <= 0 || s2a2 <= 0) return false;
  const double s = std::sqrt(s2);
  const double asp = std::sqrt(s2a2 / s2);
  // R(θ) = A·R(−φ)·diag(1, 1/a)·R(φ) / s
  const cv::Matx22d am(m(0, 0), m(0, 1), m(1, 0), m(1, 1));
  const cv::Matx22d r =
      am * rot(-phi) * cv::Matx22d(1.0, 0.0, 0.0, 1.0 / asp) * rot(phi) * (1.0 / s);
  st->cx = m(0, 2);
  st->cy = m(1, 2);
  st->rotation = wrapAngle(std::atan2(r(1, 0), r(0, 0)));
  st->scale = s;
  st->aspect = asp;
  st->skew = phi;
  return true;
}

AffineState boxToState(const cv::Rect2d& box, int template_size) {
  AffineState st;
  st.cx = box.x + (box.width - 1.0) / 2.0;
  st.cy = box.y + (box.height - 1.0) / 2.0;
  st.scale = box.width / template_size;
  st.aspect = box.height / box.width;
  return st;
}

std::array<cv::Point2d, 4> stateCorners(const AffineState& st, int template_size) {
  const cv::Matx23d m = stateToMatrix(st);
  const double h = template_size / 2.0;
  const double uv[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  std::array<cv::Point2d, 4> out;
  for (int k = 0; k < 4; ++k) {
    out[k].x = m(0, 0) * uv[k][0] + m(0, 1) * uv[k][1] + m(0, 2);
    out[k].y = m(1, 0) * uv[k][0] + m(1, 1) * uv[k][1] + m(1, 2);
  }
  return out;
}

cv::Rect2d stateBox(const AffineState& st, int template_size) {
  const double w = st.scale * template_size;
  const double h = st.scale * st.aspect * template_size;
  return cv::Rect2d(st.cx - (w - 1.0) / 2.0, st.cy - (h - 1.0) / 2.0, w, h);
}

void samplePatches(const cv::Mat& grey, const std::vector<AffineState>& states, int side,
                   Eigen::MatrixXf* patches, cv::Mat* map_buffer) {
  CV_Assert(grey.type() == CV_32FC1);
  const int n = static_cast<int>(states.size());
  patches->resize(side * side, n);
  if (n == 0) return;
  cv::Mat local_map;
  cv::Mat& map = map_buffer ? *map_buffer : local_map;
  // The remap output, (side·n) × side, is laid over the Eigen matrix: patch k occupies rows
  // [k·side, (k+1)·side), contiguous, which is exactly column k of the column-major matrix.
  cv::Mat out(side * n, side, CV_32FC1, patches->data());
  remapBatched(grey, states, side, cv::BORDER_CONSTANT, cv::Scalar(kOutsideGrey), &map, &out);
}

void mirrorPatch(Eigen::Ref<Eigen::VectorXf> patch, int side) {
  if (side <= 0 || patch.size() != static_cast<Eigen::Index>(side) * side) {
    throw std::invalid_argument("mirrorPatch: the patch has " + std::to_string(patch.size()) +
                                " values, not " + std::to_string(side) + "^2");
  }
  for (int y = 0; y < side; ++y) {
    float* row = patch.data() + static_cast<Eigen::Index>(y) * side;
    std::reverse(row, row + side);
  }
}

void mirrorPatches(Eigen::Ref<Eigen::MatrixXf> patches, int side) {
  for (Eigen::Index i = 0; i < patches.cols(); ++i) mirrorPatch(patches.col(i), side);
}

void sampleColourPatches(const cv::Mat& bgr, const std::vector<AffineState>& states,
                         int patch_size, cv::Mat* stacked) {
  if (states.empty()) {
    stacked->release();
    return;
  }
  const int n = static_cast<int>(states.size());
  stacked->create(patch_size * n, patch_size, bgr.type());
  cv::Mat map;
  remapBatched(bgr, states, patch_size, cv::BORDER_REPLICATE, cv::Scalar(), &map, stacked);
}

}  // namespace sht
