#include "sht_tracker/warp.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "avx512.hpp"
#include "fp_contract.hpp"
#include "work_pool.hpp"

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
void remapBatched(const cv::Mat& src, const AffineState* states, int n, int side,
                  int border, const cv::Scalar& border_value, cv::Mat* map, cv::Mat* out) {
  const int per_batch = std::max(1, (SHRT_MAX - 1) / side);
  for (int start = 0; start < n; start += per_batch) {
    const int count = std::min(per_batch, n - start);
    buildMap(states + start, count, side, map);
    cv::Mat rows = out->rowRange(start * side, (start + count) * side);
    const uchar* data = rows.data;
    cv::remap(src, rows, *map, cv::noArray(), cv::INTER_LINEAR, border, border_value);
    CV_Assert(rows.data == data);
  }
}

// cv::remap's bilinear weights for its 1/32-pixel grid (imgwarp.cpp, BilinearTab_f): entry
// 32·fy + fx holds (1−fy/32)(1−fx/32), (1−fy/32)·fx/32, fy/32·(1−fx/32), fy/32·fx/32, each exact
// in float.
struct RemapWeights {
  alignas(64) float w[32 * 32][4];
  RemapWeights() {
    const float scale = 1.0f / 32.0f;
    for (int fy = 0; fy < 32; ++fy) {
      for (int fx = 0; fx < 32; ++fx) {
        const float vy[2] = {1.0f - fy * scale, fy * scale};
        const float vx[2] = {1.0f - fx * scale, fx * scale};
        for (int a = 0; a < 2; ++a) {
          for (int b = 0; b < 2; ++b) w[fy * 32 + fx][a * 2 + b] = vy[a] * vx[b];
        }
      }
    }
  }
};
const RemapWeights& remapWeights() {
  static const RemapWeights table;
  return table;
}

int saturateShort(int v) { return std::min(std::max(v, SHRT_MIN), SHRT_MAX); }

// The sampling below repeats cv::remap's float arithmetic operation for operation (four
// products summed left to right): fused multiply-adds would round differently.
SHT_FP_CONTRACT_OFF

// Samples n points (x, y interleaved in xy) of a CV_32FC1 image as cv::remap(INTER_LINEAR,
// BORDER_CONSTANT) does in OpenCV 4 (imgwarp.cpp: RemapInvoker, remapBilinear): coordinates
// rounded (to nearest even) to 1/32 pixel, the top-left pixel saturated to short, pixels
// outside the image taking `border`.
void remapLinearScalar(const cv::Mat& src, const float* xy, int n, float border, float* out) {
  const float* s0 = src.ptr<float>();
  const size_t step = src.step / sizeof(float);
  const int cols = src.cols, rows = src.rows;
  const unsigned width1 = static_cast<unsigned>(std::max(cols - 1, 0));
  const unsigned height1 = static_cast<unsigned>(std::max(rows - 1, 0));
  const RemapWeights& tab = remapWeights();
  for (int i = 0; i < n; ++i) {
    const int x = cvRound(xy[2 * i] * 32.0f), y = cvRound(xy[2 * i + 1] * 32.0f);
    const int sx = saturateShort(x >> 5), sy = saturateShort(y >> 5);
    const float* w = tab.w[(y & 31) * 32 + (x & 31)];
    if (static_cast<unsigned>(sx) < width1 && static_cast<unsigned>(sy) < height1) {
      const float* p = s0 + sy * step + sx;
      out[i] = p[0] * w[0] + p[1] * w[1] + p[step] * w[2] + p[step + 1] * w[3];
    } else if (sx >= cols || sx + 1 < 0 || sy >= rows || sy + 1 < 0) {
      out[i] = border;
    } else {
      const bool x0 = sx >= 0, x1 = sx + 1 < cols, y0 = sy >= 0, y1 = sy + 1 < rows;
      const float v0 = x0 && y0 ? s0[sy * step + sx] : border;
      const float v1 = x1 && y0 ? s0[sy * step + sx + 1] : border;
      const float v2 = x0 && y1 ? s0[(sy + 1) * step + sx] : border;
      const float v3 = x1 && y1 ? s0[(sy + 1) * step + sx + 1] : border;
      out[i] = v0 * w[0] + v1 * w[1] + v2 * w[2] + v3 * w[3];
    }
  }
}

#if SHT_HAVE_AVX512
// 16 points at a time where all four pixels of every point are inside the image (the others go
// to the scalar loop): each point's two horizontal neighbours come in one 64-bit gather per row,
// halving the gathered elements. Returns how many of the n points it sampled.
SHT_AVX512_TARGET
int remapLinear16(const cv::Mat& src, const float* xy, int n, float border, float* out) {
  int i = 0;
  if (src.step / sizeof(float) <= static_cast<size_t>(INT_MAX / 4) && src.rows < (1 << 26)) {
    const float* s0 = src.ptr<float>();
    const int step = static_cast<int>(src.step / sizeof(float));
    const __m512 k32 = _mm512_set1_ps(32.0f), inv32 = _mm512_set1_ps(1.0f / 32.0f);
    const __m512 one = _mm512_set1_ps(1.0f);
    const __m512i m31 = _mm512_set1_epi32(31), vstep = _mm512_set1_epi32(step);
    const __m512i width1 = _mm512_set1_epi32(std::max(src.cols - 1, 0));
    const __m512i height1 = _mm512_set1_epi32(std::max(src.rows - 1, 0));
    const __m512i even = _mm512_set_epi32(30, 28, 26, 24, 22, 20, 18, 16, 14, 12, 10, 8, 6, 4, 2, 0);
    const __m512i odd = _mm512_set_epi32(31, 29, 27, 25, 23, 21, 19, 17, 15, 13, 11, 9, 7, 5, 3, 1);
    for (; i + 16 <= n; i += 16) {
      const __m512 a = _mm512_loadu_ps(xy + 2 * i), b = _mm512_loadu_ps(xy + 2 * i + 16);
      const __m512i x = _mm512_cvtps_epi32(_mm512_mul_ps(_mm512_permutex2var_ps(a, even, b), k32));
      const __m512i y = _mm512_cvtps_epi32(_mm512_mul_ps(_mm512_permutex2var_ps(a, odd, b), k32));
      const __m512i sx = _mm512_srai_epi32(x, 5), sy = _mm512_srai_epi32(y, 5);
      const __mmask16 inside =
          _mm512_cmplt_epu32_mask(sx, width1) & _mm512_cmplt_epu32_mask(sy, height1);
      if (inside != 0xFFFF) {
        remapLinearScalar(src, xy + 2 * i, 16, border, out + i);
        continue;
      }
      // The weights of remapWeights(), computed: every product is exact.
      const __m512 fx = _mm512_mul_ps(_mm512_cvtepi32_ps(_mm512_and_si512(x, m31)), inv32);
      const __m512 fy = _mm512_mul_ps(_mm512_cvtepi32_ps(_mm512_and_si512(y, m31)), inv32);
      const __m512 gx = _mm512_sub_ps(one, fx), gy = _mm512_sub_ps(one, fy);
      const __m512i idx = _mm512_add_epi32(_mm512_mullo_epi32(sy, vstep), sx);
      const __m256i lo = _mm512_castsi512_si256(idx), hi = _mm512_extracti64x4_epi64(idx, 1);
      const __m512 r0lo = _mm512_castpd_ps(_mm512_i32gather_pd(lo, s0, 4));
      const __m512 r0hi = _mm512_castpd_ps(_mm512_i32gather_pd(hi, s0, 4));
      const __m512 r1lo = _mm512_castpd_ps(_mm512_i32gather_pd(lo, s0 + step, 4));
      const __m512 r1hi = _mm512_castpd_ps(_mm512_i32gather_pd(hi, s0 + step, 4));
      __m512 acc = _mm512_mul_ps(_mm512_permutex2var_ps(r0lo, even, r0hi), _mm512_mul_ps(gy, gx));
      acc = _mm512_add_ps(
          acc, _mm512_mul_ps(_mm512_permutex2var_ps(r0lo, odd, r0hi), _mm512_mul_ps(gy, fx)));
      acc = _mm512_add_ps(
          acc, _mm512_mul_ps(_mm512_permutex2var_ps(r1lo, even, r1hi), _mm512_mul_ps(fy, gx)));
      acc = _mm512_add_ps(
          acc, _mm512_mul_ps(_mm512_permutex2var_ps(r1lo, odd, r1hi), _mm512_mul_ps(fy, fx)));
      _mm512_storeu_ps(out + i, acc);
    }
  }
  return i;
}
#endif

// The values of cv::remap (INTER_LINEAR, BORDER_CONSTANT) at the n points xy: 16 at a time with
// AVX-512 where the CPU has it, the rest by the scalar loop.
void remapLinear(const cv::Mat& src, const float* xy, int n, float border, float* out) {
  int i = 0;
#if SHT_HAVE_AVX512
  if (detail::avx512Available()) i = remapLinear16(src, xy, n, border, out);
#endif
  if (i < n) remapLinearScalar(src, xy + 2 * i, n - i, border, out + i);
}

SHT_FP_CONTRACT_RESTORE

}  // namespace

void remapLinear32f(const cv::Mat& src, const cv::Mat& map, float border, cv::Mat* dst) {
  CV_Assert(src.type() == CV_32FC1 && !src.empty() && map.type() == CV_32FC2);
  dst->create(map.size(), CV_32FC1);
  for (int r = 0; r < map.rows; ++r) {
    remapLinear(src, map.ptr<float>(r), map.cols, border, dst->ptr<float>(r));
  }
}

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
                   Eigen::MatrixXf* patches, cv::Mat* map_buffer, detail::WorkPool* pool) {
  CV_Assert(grey.type() == CV_32FC1);
  const int n = static_cast<int>(states.size());
  patches->resize(side * side, n);
  if (n == 0) return;
  // Patch k is column k of the column-major matrix: its rows, side values each, one after the
  // other. One state's grid at a time (8 kB at T = 32, in cache), sampled by remapLinear: the
  // values of cv::remap over the whole batch's grid, without its per-block conversion of the
  // grid to fixed point. Each patch depends on its state alone, so chunks of states can run on
  // different threads (each with a grid buffer of its own) with the same values.
  auto sample = [&](int begin, int end, cv::Mat& map) {
    for (int k = begin; k < end; ++k) {
      buildMap(states.data() + k, 1, side, &map);
      CV_Assert(map.isContinuous());
      remapLinear(grey, map.ptr<float>(), side * side, kOutsideGrey,
                  patches->data() + static_cast<Eigen::Index>(k) * side * side);
    }
  };
  cv::Mat local_map;
  cv::Mat& map = map_buffer ? *map_buffer : local_map;
  if (!pool || pool->size() == 1) {
    sample(0, n, map);
    return;
  }
  pool->runParts(n, [&](int part, int begin, int end) {
    cv::Mat part_map;  // 8 kB, allocated once per part and call
    sample(begin, end, part == 0 ? map : part_map);
  });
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
                         int patch_size, cv::Mat* stacked, detail::WorkPool* pool) {
  if (states.empty()) {
    stacked->release();
    return;
  }
  const int n = static_cast<int>(states.size());
  stacked->create(patch_size * n, patch_size, bgr.type());
  // Every output pixel of cv::remap depends on its own grid entry only, so chunks of states
  // remapped into their own rows give the same patches.
  auto sample = [&](int begin, int end) {
    cv::Mat map;
    cv::Mat rows = stacked->rowRange(begin * patch_size, end * patch_size);
    remapBatched(bgr, states.data() + begin, end - begin, patch_size, cv::BORDER_REPLICATE,
                 cv::Scalar(), &map, &rows);
  };
  if (!pool || pool->size() == 1) {
    sample(0, n);
  } else {
    pool->run(n, sample);
  }
}

}  // namespace sht
