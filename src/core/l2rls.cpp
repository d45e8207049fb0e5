#include "sht_tracker/l2rls.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "avx512.hpp"
#include "fp_contract.hpp"
#include "work_pool.hpp"

namespace sht {
namespace {

#if SHT_HAVE_AVX512
// The residual scores of 16 patches at once, lane q for patch q, each lane summing its pixels in
// the order of the scalar loop of evaluate() (per row in float, rows in double): the same
// values. Hand-written because the compiler keeps an ordered float sum scalar; 16 independent
// sums run side by side here. dt: (y − μ − U c) of pixel p of patch q at dt[16 p + q]; at: the
// square coefficients of block b at at[16 b + q]; blk: the block of each pixel. (Gathering
// the 16 values straight from the patch columns measured slower than such copies.)
SHT_FP_CONTRACT_OFF
SHT_AVX512_TARGET
void residualSums16(const float* dt, const float* at, const int* blk, int side, float tau,
                    double* r2_out, double* e1_out, int* occluded_out) {
  const __m512 vtau = _mm512_set1_ps(tau), zero = _mm512_setzero_ps();
  const __m512i sign = _mm512_set1_epi32(0x7fffffff);
  __m512d r2_lo = _mm512_setzero_pd(), r2_hi = _mm512_setzero_pd();
  __m512d e1_lo = _mm512_setzero_pd(), e1_hi = _mm512_setzero_pd();
  __m512i occluded = _mm512_setzero_si512();
  const __m512i one = _mm512_set1_epi32(1);
  for (int i = 0; i < side; ++i) {
    __m512 r2_row = zero, e1_row = zero;
    for (int j = 0; j < side; ++j) {
      const int p = i * side + j;
      const __m512 e = _mm512_loadu_ps(at + 16 * blk[p]);
      const __m512 r = _mm512_sub_ps(_mm512_loadu_ps(dt + 16 * p), e);
      const __m512 ae = _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(e), sign));
      const __mmask16 occ = _mm512_cmp_ps_mask(ae, vtau, _CMP_GE_OQ);
      occluded = _mm512_mask_add_epi32(occluded, occ, occluded, one);
      r2_row = _mm512_add_ps(r2_row, _mm512_mask_blend_ps(occ, _mm512_mul_ps(r, r), zero));
      e1_row = _mm512_add_ps(e1_row, ae);
    }
    r2_lo = _mm512_add_pd(r2_lo, _mm512_cvtps_pd(_mm512_castps512_ps256(r2_row)));
    r2_hi = _mm512_add_pd(r2_hi, _mm512_cvtps_pd(_mm256_castpd_ps(
                                     _mm512_extractf64x4_pd(_mm512_castps_pd(r2_row), 1))));
    e1_lo = _mm512_add_pd(e1_lo, _mm512_cvtps_pd(_mm512_castps512_ps256(e1_row)));
    e1_hi = _mm512_add_pd(e1_hi, _mm512_cvtps_pd(_mm256_castpd_ps(
                                     _mm512_extractf64x4_pd(_mm512_castps_pd(e1_row), 1))));
  }
  _mm512_storeu_pd(r2_out, r2_lo);
  _mm512_storeu_pd(r2_out + 8, r2_hi);
  _mm512_storeu_pd(e1_out, e1_lo);
  _mm512_storeu_pd(e1_out + 8, e1_hi);
  _mm512_storeu_si512(occluded_out, occluded);
}
SHT_FP_CONTRACT_RESTORE

// out[16 p + q] = a[q·stride + p] − b[q·stride + p] (b null: a alone) for p < count, q < 16: the
// pixel-major copy residualSums16 reads, 16×16 blocks transposed in registers.
SHT_AVX512_TARGET
void transposeLanes16(const float* a, const float* b, int stride, int count, float* out) {
  int p0 = 0;
  for (; p0 + 16 <= count; p0 += 16) {
    __m512 r[16], t[16];
    for (int q = 0; q < 16; ++q) {
      const __m512 v = _mm512_loadu_ps(a + static_cast<size_t>(q) * stride + p0);
      r[q] = b ? _mm512_sub_ps(v, _mm512_loadu_ps(b + static_cast<size_t>(q) * stride + p0)) : v;
    }
    // 4×4 transposes inside each 128-bit lane, then the lanes regrouped.
    for (int i = 0; i < 8; ++i) {
      t[2 * i] = _mm512_unpacklo_ps(r[2 * i], r[2 * i + 1]);
      t[2 * i + 1] = _mm512_unpackhi_ps(r[2 * i], r[2 * i + 1]);
    }
    for (int i = 0; i < 4; ++i) {
      const __m512d t0 = _mm512_castps_pd(t[4 * i]), t1 = _mm512_castps_pd(t[4 * i + 1]);
      const __m512d t2 = _mm512_castps_pd(t[4 * i + 2]), t3 = _mm512_castps_pd(t[4 * i + 3]);
      r[4 * i] = _mm512_castpd_ps(_mm512_unpacklo_pd(t0, t2));
      r[4 * i + 1] = _mm512_castpd_ps(_mm512_unpackhi_pd(t0, t2));
      r[4 * i + 2] = _mm512_castpd_ps(_mm512_unpacklo_pd(t1, t3));
      r[4 * i + 3] = _mm512_castpd_ps(_mm512_unpackhi_pd(t1, t3));
    }
    for (int j = 0; j < 4; ++j) {
      t[j] = _mm512_shuffle_f32x4(r[j], r[4 + j], 0x88);
      t[4 + j] = _mm512_shuffle_f32x4(r[j], r[4 + j], 0xdd);
      t[8 + j] = _mm512_shuffle_f32x4(r[8 + j], r[12 + j], 0x88);
      t[12 + j] = _mm512_shuffle_f32x4(r[8 + j], r[12 + j], 0xdd);
    }
    for (int j = 0; j < 4; ++j) {
      _mm512_storeu_ps(out + 16 * (p0 + j), _mm512_shuffle_f32x4(t[j], t[8 + j], 0x88));
      _mm512_storeu_ps(out + 16 * (p0 + 8 + j), _mm512_shuffle_f32x4(t[j], t[8 + j], 0xdd));
      _mm512_storeu_ps(out + 16 * (p0 + 4 + j), _mm512_shuffle_f32x4(t[4 + j], t[12 + j], 0x88));
      _mm512_storeu_ps(out + 16 * (p0 + 12 + j), _mm512_shuffle_f32x4(t[4 + j], t[12 + j], 0xdd));
    }
  }
  for (; p0 < count; ++p0) {
    for (int q = 0; q < 16; ++q) {
      const size_t i = static_cast<size_t>(q) * stride + p0;
      out[16 * p0 + q] = b ? a[i] - b[i] : a[i];
    }
  }
}
#endif

// Patches are coded in chunks of kChunk columns: the scratch matrices stay a fixed size (no
// per-frame allocation) and small enough for the cache.
constexpr int kChunk = 64;

// One patch's residual sums: ‖r‖² (r zeroed on occluded pixels), ‖e‖₁ and the occluded count.
struct ResidualSums {
  double r2 = 0.0, e1 = 0.0;
  int occluded = 0;
};

// The sums of the patch with y − μ at y, U c at u and square coefficients a (per row in float,
// rows in double); e = B a into occ when given.
ResidualSums residualSums(const float* y, const float* u, const float* a, int side, float tau,
                          float* occ) {
  const int half = side / 2;
  ResidualSums s;
  for (int i = 0; i < side; ++i) {
    const float* arow = a + (i / 2) * half;
    const int row = i * side;
    float r2_row = 0.0f, e1_row = 0.0f;
    for (int j = 0; j < side; ++j) {
      const float e = arow[j / 2];  // e = B a: the block's coefficient on each of its pixels
      const float r = y[row + j] - u[row + j] - e;
      const float ae = std::fabs(e);
      // The residual is zeroed where the square templates claim the pixel (occluded).
      const bool occluded_pixel = ae >= tau;
      s.occluded += occluded_pixel;
      r2_row += occluded_pixel ? 0.0f : r * r;
      e1_row += ae;
      if (occ) occ[row + j] = e;
    }
    s.r2 += r2_row;
    s.e1 += e1_row;
  }
  return s;
}

// The scores of patch p from its sums (the one expression for both residual loops).
void storeScores(int p, double r2, double e1, int occluded, const Params& params, double inv_d,
                 L2RlsScores* scores) {
  const double err = (r2 + params.occlusion_penalty * e1) * inv_d;
  scores->error(p) = static_cast<float>(err);
  scores->reconstruction(p) = static_cast<float>(r2 * inv_d);
  scores->occlusion_ratio(p) = static_cast<float>(occluded * inv_d);
  scores->confidence(p) = static_cast<float>(std::exp(-err / params.likelihood_scale));
}

}  // namespace

void L2RlsModel::init(const Eigen::VectorXf& first_patch, int template_size,
                      const Params& params) {
  (void)params;
  side_ = template_size;
  dim_ = template_size * template_size;
  blocks_ = (template_size / 2) * (template_size / 2);
  // Samples outside the image (negative, warp.hpp kOutsideGrey) take the mean of the others.
  Eigen::VectorXf first = first_patch;
  const Eigen::ArrayXf inside = (first.array() >= 0.0f).cast<float>();
  const float fill = inside.sum() > 0.0f ? (first.array() * inside).sum() / inside.sum() : 0.5f;
  for (int i = 0; i < first.size(); ++i) {
    if (!(first(i) >= 0.0f)) first(i) = fill;
  }
  pca_.reset(first.cast<double>(), 1.0);
  pending_.clear();
  refreshDictionary();
}

void L2RlsModel::refreshDictionary() {
  basis_ = pca_.basis().cast<float>();
  mean_ = pca_.mean().cast<float>();
  blockSums(basis_, &w_);
}

Eigen::MatrixXf L2RlsModel::schurInverse(double lambda, double square_lambda) const {
  const int k = static_cast<int>(basis_.cols());
  Eigen::MatrixXd s = (1.0 + lambda) * Eigen::MatrixXd::Identity(k, k) -
                      (w_.transpose() * w_).cast<double>() / (4.0 + square_lambda);
  return s.ldlt().solve(Eigen::MatrixXd::Identity(k, k)).cast<float>();
}

void L2RlsModel::blockSums(const Eigen::MatrixXf& x, Eigen::MatrixXf* out) const {
  const int half = side_ / 2;
  out->resize(blocks_, x.cols());
  for (int n = 0; n < x.cols(); ++n) {
    const float* col = x.col(n).data();
    float* o = out->col(n).data();
    for (int bi = 0; bi < half; ++bi) {
      const float* r0 = col + (2 * bi) * side_;
      const float* r1 = r0 + side_;
      for (int bj = 0; bj < half; ++bj) {
        o[bi * half + bj] = r0[2 * bj] + r0[2 * bj + 1] + r1[2 * bj] + r1[2 * bj + 1];
      }
    }
  }
}

Eigen::MatrixXf L2RlsModel::squareTemplates() const {
  const int half = side_ / 2;
  Eigen::MatrixXf b = Eigen::MatrixXf::Zero(dim_, blocks_);
  for (int i = 0; i < side_; ++i) {
    for (int j = 0; j < side_; ++j) b(i * side_ + j, (i / 2) * half + j / 2) = 1.0f;
  }
  return b;
}

// Normal equations [(1+λ)I  Wᵀ; W  (4+λe)I][c; a] = [Uᵀy; Bᵀy]; eliminate a (BᵀB = 4I):
// c = S⁻¹(Uᵀy − WᵀBᵀy/(4+λe)),  a = (Bᵀy − W c)/(4+λe),  S = (1+λ)I − WᵀW/(4+λe).
// Codes patches [start, start + m) into w: centred = y − μ, recon = U c, coef_a = a.
void L2RlsModel::codeChunk(Workspace& w, const Eigen::MatrixXf& patches, int start, int m,
                           float inv4, const Eigen::MatrixXf& sinv,
                           const Eigen::MatrixXf& w_scaled) const {
  const int k = static_cast<int>(basis_.cols());
  if (w.centred.rows() != dim_ || w.centred.cols() != kChunk) {
    w.centred.resize(dim_, kChunk);
    w.recon.resize(dim_, kChunk);
  }
  auto centred = w.centred.leftCols(m);
  centred.noalias() = patches.middleCols(start, m).colwise() - mean_;  // y − μ
  blockSums(w.centred, &w.bty);  // Bᵀ(y − μ) (only the first m columns are used)
  auto bty = w.bty.leftCols(m);
  w.coef_a.resize(blocks_, kChunk);
  auto coef_a = w.coef_a.leftCols(m);
  coef_a.noalias() = bty * inv4;
  auto recon = w.recon.leftCols(m);
  if (k > 0) {
    w.rhs.resize(k, kChunk);
    w.coef_c.resize(k, kChunk);
    auto rhs = w.rhs.leftCols(m);
    auto c = w.coef_c.leftCols(m);
    rhs.noalias() = basis_.transpose() * centred;
    rhs.noalias() -= w_scaled.transpose() * bty;
    c.noalias() = sinv * rhs;
    coef_a.noalias() -= w_scaled * c;
    recon.noalias() = basis_ * c;  // U c
  } else {
    recon.setZero();
  }
}

// The AVX-512 residual loop over the first multiple of 16 of the chunk's m patches (no
// occlusion output); returns how many it scored (0 where the CPU has no AVX-512).
int L2RlsModel::scoreLanes16(Workspace& w, int start, int m, const Params& params,
                             L2RlsScores* scores) const {
  int q0 = 0;
#if SHT_HAVE_AVX512
  if (!detail::avx512Available()) return 0;
  const int half = side_ / 2;
  const float tau = static_cast<float>(params.occlusion_threshold);
  const double inv_d = 1.0 / dim_;
  if (static_cast<int>(w.block_of.size()) != dim_) {
    w.block_of.resize(static_cast<size_t>(dim_));
    for (int i = 0; i < side_; ++i) {
      for (int j = 0; j < side_; ++j) w.block_of[static_cast<size_t>(i * side_ + j)] = (i / 2) * half + j / 2;
    }
  }
  w.lanes.resize(16, dim_ + blocks_);
  for (; q0 + 16 <= m; q0 += 16) {
    // Patch-major copies (16 values of a pixel side by side) of the residual before the
    // square templates and of their coefficients.
    transposeLanes16(w.centred.col(q0).data(), w.recon.col(q0).data(),
                     static_cast<int>(w.centred.outerStride()), dim_, w.lanes.data());
    transposeLanes16(w.coef_a.col(q0).data(), nullptr, static_cast<int>(w.coef_a.outerStride()),
                     blocks_, w.lanes.data() + 16 * static_cast<size_t>(dim_));
    double r2[16], e1[16];
    int occluded[16];
    residualSums16(w.lanes.data(), w.lanes.data() + 16 * dim_, w.block_of.data(), side_,
                   tau, r2, e1, occluded);
    for (int q = 0; q < 16; ++q) {
      storeScores(start + q0 + q, r2[q], e1[q], occluded[q], params, inv_d, scores);
    }
  }
#else
  (void)w, (void)start, (void)m, (void)params, (void)scores;
#endif
  return q0;
}

void L2RlsModel::evaluate(const Eigen::MatrixXf& patches, const Params& params,
                          L2RlsScores* scores, Eigen::MatrixXf* occlusion,
                          detail::WorkPool* pool) const {
  const int n = static_cast<int>(patches.cols());
  const int k = static_cast<int>(basis_.cols());
  const float inv4 = static_cast<float>(1.0 / (4.0 + params.square_lambda));
  const Eigen::MatrixXf sinv =
      k > 0 ? schurInverse(params.lambda, params.square_lambda) : Eigen::MatrixXf();
  const Eigen::MatrixXf w_scaled = w_ * inv4;

  scores->error.resize(n);
  scores->reconstruction.resize(n);
  scores->occlusion_ratio.resize(n);
  scores->confidence.resize(n);
  if (occlusion) occlusion->resize(dim_, n);
  const float tau = static_cast<float>(params.occlusion_threshold);
  const double inv_d = 1.0 / dim_;

  // With a pool, whole chunks go to its threads, each with a workspace of its own: chunk c is
  // columns [64c, 64c + 64) whatever the pool size, so every product has the same shape and
  // every score the same value (Eigen's GEMM blocking depends on the shape).
  auto codeAndScore = [&](Workspace& w, int start) {
    const int m = std::min(kChunk, n - start);
    codeChunk(w, patches, start, m, inv4, sinv, w_scaled);
    const int q0 = !occlusion && m >= 16 ? scoreLanes16(w, start, m, params, scores) : 0;
    for (int q = q0; q < m; ++q) {
      const int p = start + q;
      const ResidualSums s =
          residualSums(w.centred.col(q).data(), w.recon.col(q).data(), w.coef_a.col(q).data(),
                       side_, tau, occlusion ? occlusion->col(p).data() : nullptr);
      storeScores(p, s.r2, s.e1, s.occluded, params, inv_d, scores);
    }
  };
  const int chunks = (n + kChunk - 1) / kChunk;
  const int parts = pool ? pool->parts(chunks) : 1;
  if (parts <= 1) {
    for (int c = 0; c < chunks; ++c) codeAndScore(ws_, c * kChunk);
    return;
  }
  if (static_cast<int>(part_ws_.size()) < parts - 1) part_ws_.resize(static_cast<size_t>(parts - 1));
  pool->runParts(chunks, [&](int part, int begin, int end) {
    Workspace& w = part == 0 ? ws_ : part_ws_[static_cast<size_t>(part - 1)];
    for (int c = begin; c < end; ++c) codeAndScore(w, c * kChunk);
  });
}

double L2RlsModel::addTrackedPatch(const Eigen::VectorXf& patch, const Params& params) {
  L2RlsScores s;
  Eigen::MatrixXf e;
  evaluate(patch, params, &s, &e);
  const double ratio = s.occlusion_ratio(0);
  if (ratio <= params.occlusion_ratio_skip) {
    Eigen::VectorXf clean = patch;
    // Samples outside the image (negative, kOutsideGrey) never enter the model.
    for (int i = 0; i < dim_; ++i) {
      if (!(clean(i) >= 0.0f)) clean(i) = mean_(i);
    }
    if (ratio >= params.occlusion_ratio_add) {
      // Partly occluded: the occluded pixels take the mean's value before the update.
      const float tau = static_cast<float>(params.occlusion_threshold);
      for (int i = 0; i < dim_; ++i) {
        if (std::fabs(e(i, 0)) >= tau) clean(i) = mean_(i);
      }
    }
    pending_.push_back(clean);
  }
  if (static_cast<int>(pending_.size()) >= params.update_interval) {
    Eigen::MatrixXd batch(dim_, static_cast<int>(pending_.size()));
    for (size_t i = 0; i < pending_.size(); ++i) {
      batch.col(static_cast<int>(i)) = pending_[i].cast<double>();
    }
    pca_.update(batch, params.forgetting_factor, params.max_basis);
    pending_.clear();
    refreshDictionary();
  }
  return ratio;
}

Eigen::VectorXf L2RlsModel::solveDirect(const Eigen::VectorXf& patch, double lambda,
                                        double square_lambda) const {
  const int k = static_cast<int>(basis_.cols());
  Eigen::MatrixXd d(dim_, k + blocks_);
  d.leftCols(k) = basis_.cast<double>();
  d.rightCols(blocks_) = squareTemplates().cast<double>();
  const Eigen::VectorXd y = (patch - mean_).cast<double>();
  Eigen::VectorXd ridge(k + blocks_);
  ridge.head(k).setConstant(lambda);
  ridge.tail(blocks_).setConstant(square_lambda);
  const Eigen::MatrixXd a = d.transpose() * d + Eigen::MatrixXd(ridge.asDiagonal());
  return a.ldlt().solve(d.transpose() * y).cast<float>();
}

Eigen::VectorXf L2RlsModel::solveFast(const Eigen::VectorXf& patch, double lambda,
                                      double square_lambda) const {
  const int k = static_cast<int>(basis_.cols());
  const float inv4 = static_cast<float>(1.0 / (4.0 + square_lambda));
  const Eigen::MatrixXf centred = patch - mean_;
  Eigen::MatrixXf bty;
  blockSums(centred, &bty);
  Eigen::VectorXf out(k + blocks_);
  if (k > 0) {
    const Eigen::VectorXf c =
        schurInverse(lambda, square_lambda) * (basis_.transpose() * centred - w_.transpose() * bty * inv4);
    out.head(k) = c;
    out.tail(blocks_) = (bty - w_ * c) * inv4;
  } else {
    out = bty * inv4;
  }
  return out;
}

}  // namespace sht
