// Linear refinement search (paper §V-B): the alternating solver against generic KKT solves,
// clipping, fallbacks, and the state combination.
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sht_tracker/refinement.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::MatrixXd randomMatrix(int rows, int cols, std::mt19937* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) m(i, j) = normal(*rng);
  }
  return m;
}

// Orthonormal d×k basis (like the PCA basis U the tracker passes).
Eigen::MatrixXd orthonormalBasis(int d, int k, std::mt19937* rng) {
  const Eigen::MatrixXd a = randomMatrix(d, k, rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  return qr.householderQ() * Eigen::MatrixXd::Identity(d, k);
}

// ε of the solver: refine_ridge · trace(MᵀM)/Nl.
double ridgeOf(const Eigen::MatrixXd& m, const sht::Params& p) {
  return p.refine_ridge * (m.transpose() * m).trace() / m.cols();
}

// Generic equality-constrained least squares by its KKT system (dense LU):
// min ‖Mα − ŷ‖² + ε‖α‖² s.t. Σα = 1.
Eigen::VectorXd alphaStepKkt(const Eigen::MatrixXd& m, const Eigen::VectorXd& y, double eps) {
  const int n = static_cast<int>(m.cols());
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + 1, n + 1);
  kkt.topLeftCorner(n, n) = m.transpose() * m + eps * Eigen::MatrixXd::Identity(n, n);
  kkt.block(0, n, n, 1).setOnes();
  kkt.block(n, 0, 1, n).setOnes();
  Eigen::VectorXd rhs(n + 1);
  rhs.head(n) = m.transpose() * y;
  rhs(n) = 1.0;
  return kkt.fullPivLu().solve(rhs).head(n);
}

// The whole problem min ‖Mα − Dβ‖² + κ‖β‖² + ε‖α‖² s.t. Σα = 1 by its KKT system.
Eigen::VectorXd jointKkt(const Eigen::MatrixXd& m, const Eigen::MatrixXd& d, double kappa,
                         double eps) {
  const int n = static_cast<int>(m.cols()), k = static_cast<int>(d.cols());
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + k + 1, n + k + 1);
  kkt.topLeftCorner(n, n) = m.transpose() * m + eps * Eigen::MatrixXd::Identity(n, n);
  kkt.block(0, n, n, k) = -m.transpose() * d;
  kkt.block(n, 0, k, n) = -d.transpose() * m;
  kkt.block(n, n, k, k) = d.transpose() * d + kappa * Eigen::MatrixXd::Identity(k, k);
  kkt.block(0, n + k, n, 1).setOnes();
  kkt.block(n + k, 0, 1, n).setOnes();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + k + 1);
  rhs(n + k) = 1.0;
  return kkt.fullPivLu().solve(rhs).head(n);
}

}  // namespace

TEST(Refinement, OneIterationEqualsKktAlphaStep) {
  std::mt19937 rng(11);
  const Eigen::MatrixXd m = randomMatrix(200, 6, &rng);
  const Eigen::MatrixXd d = orthonormalBasis(200, 8, &rng);
  Eigen::VectorXd alpha0(6);
  alpha0 << 0.9, 0.5, 0.3, 0.2, 0.1, 0.05;
  sht::Params p;
  p.refine_max_iterations = 1;
  const sht::RefinementResult r = sht::refineCombination(m, d, alpha0, p);
  ASSERT_EQ(r.iterations, 1);
  // β(1) = (DᵀD + κI)⁻¹Dᵀ M α(0) (eq. betasol), then the α step for ŷ = Dβ(1) (eq. alphsol).
  const Eigen::VectorXd a0 = alpha0 / alpha0.sum();
  const Eigen::MatrixXd kmat = d.transpose() * d + p.refine_kappa * Eigen::MatrixXd::Identity(8, 8);
  const Eigen::VectorXd beta = kmat.fullPivLu().solve(d.transpose() * (m * a0));
  const Eigen::VectorXd expected = alphaStepKkt(m, d * beta, ridgeOf(m, p));
  EXPECT_LT((r.alpha_raw - expected).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LT((r.beta - beta).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_NEAR(r.alpha_raw.sum(), 1.0, 1e-12);  // Σα = 1 holds at every step
}

TEST(Refinement, ConvergesToJointKktSolution) {
  std::mt19937 rng(5);
  const int dim = 300, nl = 5, k = 10;
  const Eigen::MatrixXd d = orthonormalBasis(dim, k, &rng);
  // Candidates partly inside the span of D (as real patches are), partly off it by different
  // amounts, so that the optimum is far from the start α(0).
  Eigen::VectorXd off(nl);
  off << 0.1, 0.3, 0.6, 1.0, 1.5;
  const Eigen::MatrixXd m =
      d * randomMatrix(k, nl, &rng) + randomMatrix(dim, nl, &rng) * off.asDiagonal();
  sht::Params p;
  p.refine_max_iterations = 100000;
  p.refine_tolerance = 1e-14;
  Eigen::VectorXd alpha0(nl);
  alpha0 << 1, 2, 3, 4, 5;
  const sht::RefinementResult r = sht::refineCombination(m, d, alpha0, p);
  ASSERT_TRUE(r.converged) << r.iterations << " iterations";
  const Eigen::VectorXd expected = jointKkt(m, d, p.refine_kappa, ridgeOf(m, p));
  EXPECT_LT((r.alpha_raw - expected).lpNorm<Eigen::Infinity>(), 1e-6)
      << "solver " << r.alpha_raw.transpose() << "\nKKT    " << expected.transpose();
  // α* = max(α, 0) renormalised.
  const Eigen::VectorXd clipped = expected.cwiseMax(0.0);
  EXPECT_LT((r.alpha - clipped / clipped.sum()).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT(r.alpha_raw.minCoeff(), 0.0);  // this problem's optimum has a negative weight ...
  EXPECT_EQ(r.alpha(4), 0.0);              // ... which α* clips
  EXPECT_GE(r.alpha.minCoeff(), 0.0);
  EXPECT_NEAR(r.alpha.sum(), 1.0, 1e-12);
  EXPECT_EQ(r.source, "solved");
}

TEST(Refinement, NonOrthonormalDictionaryAlsoMatchesKkt) {
  std::mt19937 rng(23);
  const Eigen::MatrixXd d = randomMatrix(120, 7, &rng);  // DᵀD far from I
  const Eigen::MatrixXd m = d * randomMatrix(7, 4, &rng) + randomMatrix(120, 4, &rng);
  sht::Params p;
  p.refine_kappa = 0.5;
  p.refine_max_iterations = 100000;
  p.refine_tolerance = 1e-14;
  const sht::RefinementResult r = sht::refineCombination(m, d, Eigen::VectorXd::Ones(4), p);
  ASSERT_TRUE(r.converged);
  EXPECT_LT((r.alpha_raw - jointKkt(m, d, 0.5, ridgeOf(m, p))).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(Refinement, FavoursTheCandidateTheDictionaryExplains) {
  std::mt19937 rng(3);
  const Eigen::MatrixXd d = orthonormalBasis(256, 6, &rng);
  Eigen::MatrixXd m(256, 3);
  m.col(0) = d * randomMatrix(6, 1, &rng);                 // inside span(D)
  m.col(1) = m.col(0) + 0.8 * randomMatrix(256, 1, &rng);  // off it
  m.col(2) = m.col(0) + 0.8 * randomMatrix(256, 1, &rng);  // off it
  sht::Params p;
  p.refine_max_iterations = 1000;
  const sht::RefinementResult r = sht::refineCombination(m, d, Eigen::VectorXd::Ones(3), p);
  EXPECT_GT(r.alpha(0), 0.8);
  EXPECT_GT(r.alpha(0), r.alpha(1));
  EXPECT_GT(r.alpha(0), r.alpha(2));
}

TEST(Refinement, IdenticalCandidatesGiveThatCandidate) {
  std::mt19937 rng(8);
  const Eigen::MatrixXd d = orthonormalBasis(64, 4, &rng);
  const Eigen::VectorXd v = randomMatrix(64, 1, &rng);
  const Eigen::MatrixXd m = v.replicate(1, 5);  // MᵀM has rank 1: the ridge keeps it solvable
  Eigen::VectorXd alpha0(5);
  alpha0 << 5, 4, 3, 2, 1;
  sht::Params p;
  const sht::RefinementResult r = sht::refineCombination(m, d, alpha0, p);
  ASSERT_TRUE(r.alpha.allFinite());
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_NEAR(r.alpha.sum(), 1.0, 1e-12);
  // Every α with Σα = 1 gives the same Mα; the ridge picks the minimum-norm one: uniform.
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(r.alpha(i), 0.2, 1e-9);
  sht::AffineState s;
  s.cx = 101.25;
  s.cy = 57.5;
  s.rotation = 0.1;
  s.scale = 1.7;
  s.aspect = 1.3;
  s.skew = 0.01;
  const sht::AffineState c = sht::combineStates(std::vector<sht::AffineState>(5, s), r.alpha);
  EXPECT_NEAR(c.cx, s.cx, 1e-12);
  EXPECT_NEAR(c.cy, s.cy, 1e-12);
  EXPECT_NEAR(c.rotation, s.rotation, 1e-12);
  EXPECT_NEAR(c.scale, s.scale, 1e-12);
  EXPECT_NEAR(c.aspect, s.aspect, 1e-12);
  EXPECT_NEAR(c.skew, s.skew, 1e-12);
}

TEST(Refinement, SingularGramWithoutRidgeFallsBackToAlpha0) {
  std::mt19937 rng(9);
  const Eigen::MatrixXd d = orthonormalBasis(32, 3, &rng);
  const Eigen::MatrixXd m = Eigen::MatrixXd::Zero(32, 4);  // MᵀM = 0
  sht::Params p;
  p.refine_ridge = 0.0;
  Eigen::VectorXd alpha0(4);
  alpha0 << 1, 1, 2, 0;
  const sht::RefinementResult r = sht::refineCombination(m, d, alpha0, p);
  ASSERT_EQ(r.alpha.size(), 4);
  EXPECT_TRUE(r.alpha.allFinite());
  EXPECT_NEAR(r.alpha.sum(), 1.0, 1e-12);
  EXPECT_GE(r.alpha.minCoeff(), 0.0);
  EXPECT_EQ(r.source, "alpha0");
  EXPECT_FALSE(r.error.empty());
  EXPECT_NEAR(r.alpha(0), 0.25, 1e-12);
  EXPECT_NEAR(r.alpha(2), 0.5, 1e-12);
}

TEST(Refinement, BadInputDoesNotCrash) {
  sht::Params p;
  // No candidate.
  sht::RefinementResult r =
      sht::refineCombination(Eigen::MatrixXd(10, 0), Eigen::MatrixXd(10, 2), Eigen::VectorXd(0), p);
  EXPECT_EQ(r.alpha.size(), 0);
  EXPECT_FALSE(r.error.empty());
  // Row mismatch between M and D.
  std::mt19937 rng(1);
  r = sht::refineCombination(randomMatrix(10, 3, &rng), randomMatrix(12, 2, &rng),
                             Eigen::VectorXd::Ones(3), p);
  EXPECT_NE(r.error.find("rows"), std::string::npos) << r.error;
  EXPECT_NEAR(r.alpha.sum(), 1.0, 1e-12);
  // NaN in M.
  Eigen::MatrixXd m = randomMatrix(10, 3, &rng);
  m(4, 1) = std::nan("");
  r = sht::refineCombination(m, randomMatrix(10, 2, &rng), Eigen::VectorXd::Ones(3), p);
  EXPECT_FALSE(r.error.empty());
  EXPECT_TRUE(r.alpha.allFinite());
  EXPECT_NEAR(r.alpha(1), 1.0 / 3.0, 1e-12);
  // Unusable α0 (NaN, wrong size, negative): uniform start, solve still runs.
  Eigen::VectorXd bad(3);
  bad << 1.0, std::nan(""), 2.0;
  r = sht::refineCombination(randomMatrix(10, 3, &rng), randomMatrix(10, 2, &rng), bad, p);
  EXPECT_TRUE(r.alpha.allFinite());
  EXPECT_NEAR(r.alpha.sum(), 1.0, 1e-12);
  r = sht::refineCombination(randomMatrix(10, 3, &rng), randomMatrix(10, 2, &rng),
                             Eigen::VectorXd::Ones(7), p);
  EXPECT_TRUE(r.alpha.allFinite());
  EXPECT_EQ(r.alpha.size(), 3);
  // Empty dictionary: min ‖Mα‖² s.t. Σα = 1, i.e. g_α.
  const Eigen::MatrixXd m2 = randomMatrix(10, 3, &rng);
  r = sht::refineCombination(m2, Eigen::MatrixXd(10, 0), Eigen::VectorXd::Ones(3), p);
  EXPECT_TRUE(r.converged);
  EXPECT_LT((r.alpha_raw - alphaStepKkt(m2, Eigen::VectorXd::Zero(10), ridgeOf(m2, p)))
                .lpNorm<Eigen::Infinity>(),
            1e-9);
}

TEST(CombineStates, WeightedMeanInStateSpace) {
  sht::AffineState a, b;
  a.cx = 10;
  a.cy = 20;
  a.rotation = 0.1;
  a.scale = 1.0;
  a.aspect = 1.0;
  a.skew = 0.0;
  b.cx = 30;
  b.cy = 0;
  b.rotation = -0.3;
  b.scale = 2.0;
  b.aspect = 0.5;
  b.skew = 0.04;
  Eigen::VectorXd w(2);
  w << 0.25, 0.75;
  const sht::AffineState c = sht::combineStates({a, b}, w);
  EXPECT_NEAR(c.cx, 25.0, 1e-12);
  EXPECT_NEAR(c.cy, 5.0, 1e-12);
  EXPECT_NEAR(c.rotation, -0.2, 1e-12);
  EXPECT_NEAR(c.scale, 1.75, 1e-12);
  EXPECT_NEAR(c.aspect, 0.625, 1e-12);
  EXPECT_NEAR(c.skew, 0.03, 1e-12);
  // Weights that do not sum to 1 are renormalised.
  const sht::AffineState c2 = sht::combineStates({a, b}, 4.0 * w);
  EXPECT_NEAR(c2.cx, 25.0, 1e-12);
}

TEST(CombineStates, RotationAveragesAcrossPi) {
  sht::AffineState a, b;
  a.rotation = kPi - 0.1;
  b.rotation = -kPi + 0.1;
  Eigen::VectorXd w(2);
  w << 0.5, 0.5;
  const sht::AffineState c = sht::combineStates({a, b}, w);
  EXPECT_NEAR(std::abs(c.rotation), kPi, 1e-12);  // not 0, as a linear mean would give
  w << 0.75, 0.25;
  EXPECT_NEAR(sht::combineStates({a, b}, w).rotation, kPi - 0.05, 1e-12);
}

TEST(CombineStates, BadInputDoesNotCrash) {
  EXPECT_EQ(sht::combineStates({}, Eigen::VectorXd(0)).scale, sht::AffineState().scale);
  sht::AffineState a;
  a.cx = 3;
  sht::AffineState b;
  b.cx = 9;
  EXPECT_EQ(sht::combineStates({a, b}, Eigen::VectorXd::Ones(3)).cx, 3.0);  // size mismatch
  Eigen::VectorXd nan_w(2);
  nan_w << std::nan(""), 1.0;
  EXPECT_NEAR(sht::combineStates({a, b}, nan_w).cx, 6.0, 1e-12);  // uniform
}

TEST(UnoccludedRows, DropsEveryRowAnyCandidateMarksOccluded) {
  Eigen::MatrixXf e = Eigen::MatrixXf::Zero(10, 3);
  e(2, 0) = 0.2f;    // occluded in candidate 0
  e(5, 2) = -0.3f;   // occluded (negative e) in candidate 2
  e(7, 1) = 0.149f;  // just below τ: kept
  e(8, 1) = 0.15f;   // at τ: occluded (|e| ≥ τ_occ, as in the L2-RLS occlusion ratio)
  const std::vector<int> rows = sht::unoccludedRows(e, 0.15, 1);
  EXPECT_EQ(rows, (std::vector<int>{0, 1, 3, 4, 6, 7, 9}));
  // Fewer than min_rows left: empty, meaning "use every row".
  EXPECT_TRUE(sht::unoccludedRows(e, 0.15, 8).empty());
  EXPECT_TRUE(sht::unoccludedRows(e, 0.0, 1).empty());
  EXPECT_TRUE(sht::unoccludedRows(e, std::nan(""), 1).empty());
  e(0, 0) = std::nanf("");
  EXPECT_EQ(sht::unoccludedRows(e, 0.15, 1).front(), 1);  // a non-finite row is dropped
}

// The occlusion-aware refinement (refine_mask_occlusion): an occluder over part of the patch
// that the PCA dictionary alone cannot explain makes the plain solve prefer a wrong candidate;
// leaving those rows out restores the candidate the dictionary explains.
TEST(UnoccludedRows, MaskedRefinementIgnoresTheOccluder) {
  std::mt19937 rng(21);
  const int d = 256;
  const Eigen::MatrixXd dict = orthonormalBasis(d, 6, &rng);
  Eigen::MatrixXd m(d, 2);
  m.col(0) = dict * randomMatrix(6, 1, &rng);                 // the target, in span(D) ...
  m.col(1) = m.col(0) + 0.5 * randomMatrix(d, 1, &rng);       // a worse candidate, off it
  m.block(0, 0, 64, 1) = 3.0 * randomMatrix(64, 1, &rng);     // ... but its first 64 pixels occluded
  m.block(0, 1, 64, 1) = dict.topRows(64) * randomMatrix(6, 1, &rng);  // there cand. 1 fits D
  sht::Params p;
  p.refine_max_iterations = 1000;
  const sht::RefinementResult plain = sht::refineCombination(m, dict, Eigen::VectorXd::Ones(2), p);
  EXPECT_GT(plain.alpha(1), plain.alpha(0));  // the occluder dominates the plain fit
  Eigen::MatrixXf occ = Eigen::MatrixXf::Zero(d, 2);
  occ.topRows(64).setConstant(0.5f);  // the square templates mark the block occluded
  const std::vector<int> rows = sht::unoccludedRows(occ, 0.15, d / 4);
  ASSERT_EQ(rows.size(), static_cast<size_t>(d - 64));
  Eigen::MatrixXd mm(rows.size(), 2), dd(rows.size(), dict.cols());
  for (size_t r = 0; r < rows.size(); ++r) {
    mm.row(static_cast<int>(r)) = m.row(rows[r]);
    dd.row(static_cast<int>(r)) = dict.row(rows[r]);
  }
  const sht::RefinementResult masked = sht::refineCombination(mm, dd, Eigen::VectorXd::Ones(2), p);
  EXPECT_GT(masked.alpha(0), 0.8);
}
