#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "sht_tracker/incremental_pca.hpp"
#include "sht_tracker/l2rls.hpp"
#include "sht_tracker/particle_filter.hpp"
#include "sht_tracker/warp.hpp"
#include "core/work_pool.hpp"

namespace {

Eigen::MatrixXd randomData(int d, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  // Low-rank structure plus noise, and a non-zero mean.
  Eigen::MatrixXd basis(d, 4), coef(4, n), x(d, n);
  for (int i = 0; i < basis.size(); ++i) basis.data()[i] = g(rng);
  for (int i = 0; i < coef.size(); ++i) coef.data()[i] = 3.0 * g(rng);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = 0.1 * g(rng);
  x += basis * coef;
  x.colwise() += Eigen::VectorXd::Constant(d, 0.5);
  return x;
}

// Distance between the subspaces spanned by orthonormal a and b (same rank).
double subspaceDistance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a * a.transpose() - b * b.transpose()).norm();
}

}  // namespace

TEST(IncrementalPca, MatchesBatchSvd) {
  const int d = 60, n = 31;
  const Eigen::MatrixXd x = randomData(d, n, 7);
  sht::IncrementalPca pca;
  pca.reset(x.col(0), 1.0);
  for (int start = 1; start < n; start += 5) {
    pca.update(x.middleCols(start, 5), 1.0, 40, 1e-12);
  }
  const Eigen::VectorXd mean = x.rowwise().mean();
  EXPECT_LT((pca.mean() - mean).norm(), 1e-9);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(x.colwise() - mean, Eigen::ComputeThinU);
  const int k = 8;
  ASSERT_GE(pca.rank(), k);
  for (int i = 0; i < k; ++i) EXPECT_NEAR(pca.singularValues()(i), svd.singularValues()(i), 1e-6);
  EXPECT_LT(subspaceDistance(pca.basis().leftCols(k), svd.matrixU().leftCols(k)), 1e-6);
  // Orthonormal basis.
  const Eigen::MatrixXd gram = pca.basis().transpose() * pca.basis();
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).norm(), 1e-9);
}

TEST(IncrementalPca, KeepsAtMostMaxBasis) {
  const Eigen::MatrixXd x = randomData(50, 40, 3);
  sht::IncrementalPca pca;
  pca.reset(x.col(0), 1.0);
  for (int s = 1; s + 5 <= 40; s += 5) pca.update(x.middleCols(s, 5), 0.95, 6);
  EXPECT_EQ(pca.rank(), 6);
}

class L2RlsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    Eigen::VectorXf first(1024);
    for (int i = 0; i < 1024; ++i) first(i) = u(rng);
    model.init(first, 32, params);
    // Ten noisy variants build a basis (two batches of five).
    std::normal_distribution<float> g(0.f, 0.05f);
    for (int k = 0; k < 10; ++k) {
      Eigen::VectorXf p = first;
      for (int i = 0; i < 1024; ++i) p(i) += g(rng);
      model.addTrackedPatch(p, params);
    }
    target = first;
  }
  sht::Params params;
  sht::L2RlsModel model;
  Eigen::VectorXf target;
};

TEST_F(L2RlsTest, FastCodingMatchesDirectSolve) {
  ASSERT_GT(model.basis().cols(), 0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  const double lambdas[][2] = {{5e-6, 5e-6}, {1e-2, 1.0}, {1.0, 0.1}, {5e-6, 8.0}};
  for (const auto& lam : lambdas) {
    const double lambda = lam[0];
    Eigen::VectorXf y(1024);
    for (int i = 0; i < 1024; ++i) y(i) = u(rng);
    const Eigen::VectorXf direct = model.solveDirect(y, lam[0], lam[1]);
    const Eigen::VectorXf fast = model.solveFast(y, lam[0], lam[1]);
    ASSERT_EQ(direct.size(), fast.size());
    EXPECT_LT((direct - fast).norm(), 1e-3 * (1.0 + direct.norm())) << "lambda " << lambda;
  }
}

TEST_F(L2RlsTest, OcclusionRatioOfCorruptedBlock) {
  // Black out a 16x16 block (a quarter of the patch): about 25% of pixels become occluded.
  Eigen::VectorXf y = target;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) y(i * 32 + j) = 1.5f;
  sht::L2RlsScores clean, occluded;
  model.evaluate(target, params, &clean);
  model.evaluate(y, params, &occluded);
  EXPECT_LT(clean.occlusion_ratio(0), 0.02);
  EXPECT_NEAR(occluded.occlusion_ratio(0), 0.25, 0.03);
  EXPECT_GT(clean.confidence(0), occluded.confidence(0));
  EXPECT_GT(clean.confidence(0), 0.0f);
  EXPECT_LE(clean.confidence(0), 1.0f);
}

TEST_F(L2RlsTest, HeavilyOccludedPatchSkipsUpdate) {
  Eigen::VectorXf y = Eigen::VectorXf::Constant(1024, 2.0f);
  const int before = model.pendingPatches();
  const double ratio = model.addTrackedPatch(y, params);
  EXPECT_GT(ratio, params.occlusion_ratio_skip);
  EXPECT_EQ(model.pendingPatches(), before);
}

TEST_F(L2RlsTest, BatchScoresEqualThoseOfTheOnePatchLoop) {
  // 150 patches, a third with an occluder: evaluate() scores 16 patches at a time where it can
  // (AVX-512 builds); with the occlusion output it takes the one-patch loop for every patch.
  // Both give every score bit for bit.
  std::mt19937 rng(21);
  std::normal_distribution<float> g(0.f, 0.1f);
  std::uniform_int_distribution<int> corner(0, 24);
  Eigen::MatrixXf batch(1024, 150);
  for (int c = 0; c < batch.cols(); ++c) {
    for (int i = 0; i < 1024; ++i) batch(i, c) = target(i) + g(rng);
    if (c % 3 == 0) {  // an occluder of 8x8 pixels
      const int y0 = corner(rng), x0 = corner(rng);
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) batch((y0 + i) * 32 + x0 + j, c) = 1.4f;
    }
  }
  sht::L2RlsScores all, one_by_one;
  Eigen::MatrixXf occlusion;
  model.evaluate(batch, params, &all);
  model.evaluate(batch, params, &one_by_one, &occlusion);
  int occluded_patches = 0;
  for (int c = 0; c < batch.cols(); ++c) {
    EXPECT_EQ(all.error(c), one_by_one.error(c)) << c;
    EXPECT_EQ(all.reconstruction(c), one_by_one.reconstruction(c)) << c;
    EXPECT_EQ(all.occlusion_ratio(c), one_by_one.occlusion_ratio(c)) << c;
    EXPECT_EQ(all.confidence(c), one_by_one.confidence(c)) << c;
    occluded_patches += all.occlusion_ratio(c) > 0.03f;
  }
  EXPECT_GE(occluded_patches, 30);  // the occluders were seen
}

TEST_F(L2RlsTest, ScoresWithAPoolEqualTheSerialCallBitForBit) {
  // evaluate() hands whole chunks of 64 patches to the pool's threads: for 1-3 threads and
  // patch counts not a multiple of 64 (nor of 16, the AVX-512 batch), every score and the
  // occlusion map equal the serial call's bit for bit.
  std::mt19937 rng(23);
  std::normal_distribution<float> g(0.f, 0.1f);
  std::uniform_int_distribution<int> corner(0, 24);
  sht::detail::WorkPool pools[] = {sht::detail::WorkPool(1), sht::detail::WorkPool(2),
                                   sht::detail::WorkPool(3)};
  for (int n : {1, 17, 63, 64, 65, 150, 600, 601}) {
    Eigen::MatrixXf batch(1024, n);
    for (int c = 0; c < n; ++c) {
      for (int i = 0; i < 1024; ++i) batch(i, c) = target(i) + g(rng);
      if (c % 3 == 0) {
        const int y0 = corner(rng), x0 = corner(rng);
        for (int i = 0; i < 8; ++i)
          for (int j = 0; j < 8; ++j) batch((y0 + i) * 32 + x0 + j, c) = 1.4f;
      }
    }
    for (bool with_occlusion : {false, true}) {
      sht::L2RlsScores serial;
      Eigen::MatrixXf serial_occ;
      model.evaluate(batch, params, &serial, with_occlusion ? &serial_occ : nullptr);
      for (auto& pool : pools) {
        sht::L2RlsScores split;
        Eigen::MatrixXf split_occ;
        model.evaluate(batch, params, &split, with_occlusion ? &split_occ : nullptr, &pool);
        for (int c = 0; c < n; ++c) {
          ASSERT_EQ(split.error(c), serial.error(c)) << n << " " << c << " " << pool.size();
          ASSERT_EQ(split.reconstruction(c), serial.reconstruction(c)) << c;
          ASSERT_EQ(split.occlusion_ratio(c), serial.occlusion_ratio(c)) << c;
          ASSERT_EQ(split.confidence(c), serial.confidence(c)) << c;
        }
        if (with_occlusion) {
          ASSERT_TRUE(split_occ == serial_occ) << n << " " << pool.size();
        }
      }
    }
  }
}

TEST(ParticleFilter, SameSeedSameParticles) {
  sht::Params p;
  sht::AffineState c;
  c.cx = 50;
  c.cy = 60;
  std::mt19937_64 a(42), b(42), other(43);
  const auto pa = sht::drawParticles(c, p, &a);
  const auto pb = sht::drawParticles(c, p, &b);
  const auto po = sht::drawParticles(c, p, &other);
  ASSERT_EQ(pa.size(), 600u);
  EXPECT_EQ(pa[0].cx, 50);  // the centre itself is kept
  bool differs = false;
  for (size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i].cx, pb[i].cx);
    EXPECT_EQ(pa[i].scale, pb[i].scale);
    differs = differs || pa[i].cx != po[i].cx;
  }
  EXPECT_TRUE(differs);
}

TEST_F(L2RlsTest, OutOfFrameSamplesScoreAsOccludedAndAreNeverLearnt) {
  // The target with a quarter of its samples out of the frame (kOutsideGrey).
  Eigen::VectorXf y = target;
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 8; ++j) y(i * 32 + j) = sht::kOutsideGrey;
  sht::L2RlsScores clean, outside;
  model.evaluate(target, params, &clean);
  model.evaluate(y, params, &outside);
  EXPECT_NEAR(outside.occlusion_ratio(0), 0.25, 0.01);  // every outside pixel marked occluded
  EXPECT_LT(outside.confidence(0), 0.5f * clean.confidence(0));
  // Learnt (ratio between add and skip): the outside pixels take the mean, never -0.5.
  for (int k = 0; k < 2 * params.update_interval; ++k) model.addTrackedPatch(y, params);
  EXPECT_GE(model.mean().minCoeff(), 0.0f);
  // A first patch with outside samples: they start the mean at the others' average.
  sht::L2RlsModel fresh;
  Eigen::VectorXf first = Eigen::VectorXf::Constant(1024, 0.4f);
  first.head(100).setConstant(sht::kOutsideGrey);
  fresh.init(first, 32, params);
  EXPECT_NEAR(fresh.mean().minCoeff(), 0.4f, 1e-6);
}

TEST(ParticleFilter, DrawAroundKeepsTheShareAroundTheOtherCentre) {
  sht::Params p;
  sht::AffineState c, o;
  c.cx = 50;
  c.cy = 60;
  o.cx = 300;
  o.cy = 200;
  o.scale = 1.5;
  std::mt19937_64 rng(7), plain_rng(7);
  std::vector<int> origin;
  const auto parts = sht::drawParticlesAround(c, o, 0.5, p, &rng, &origin);
  ASSERT_EQ(parts.size(), 600u);
  ASSERT_EQ(origin.size(), 600u);
  // The first half is exactly drawParticles around c (same generator state), the rest around o,
  // starting with o itself.
  const auto plain = sht::drawParticles(c, p, &plain_rng);
  for (size_t i = 0; i < 300; ++i) {
    EXPECT_EQ(origin[i], 0);
    EXPECT_EQ(parts[i].cx, plain[i].cx);
  }
  EXPECT_EQ(parts[300].cx, o.cx);
  EXPECT_EQ(parts[300].scale, o.scale);
  for (size_t i = 300; i < 600; ++i) {
    EXPECT_EQ(origin[i], 1);
    EXPECT_LT(std::abs(parts[i].cx - o.cx), 6 * p.sigma_x);  // drawn around o, not c
  }
  // Share 0: identical to drawParticles, generator included; NaN counts as 0.
  std::mt19937_64 r0(9), r1(9);
  const auto none = sht::drawParticlesAround(c, o, std::nan(""), p, &r0, &origin);
  const auto ref = sht::drawParticles(c, p, &r1);
  EXPECT_EQ(none.back().cx, ref.back().cx);
  EXPECT_EQ(r0(), r1());
  EXPECT_EQ(std::count(origin.begin(), origin.end(), 1), 0);
  // Share 1: all around o.
  const auto all = sht::drawParticlesAround(c, o, 1.0, p, &r0, &origin);
  EXPECT_EQ(all[0].cx, o.cx);
  EXPECT_EQ(std::count(origin.begin(), origin.end(), 1), 600);
}

// The constant-velocity prediction (motion_velocity_share): off, the state itself; on, the
// smoothed displacement of the estimates, forgotten after a lost frame.
TEST(ParticleFilter, MotionModelPredictsTheSmoothedDisplacement) {
  sht::Params p;
  p.motion_velocity_share = 0.0;
  sht::AffineState s;
  s.cx = 100;
  s.cy = 50;
  sht::MotionModel m;
  m.reset(s);
  for (int k = 1; k <= 3; ++k) {  // 10 px a frame right, 4 px up
    s.cx += 10;
    s.cy -= 4;
    m.observe(s, false, p);
  }
  // Off: the prediction is the state, whatever was observed.
  const sht::AffineState off = m.predict(s, p);
  EXPECT_EQ(off.cx, s.cx);
  EXPECT_EQ(off.cy, s.cy);
  p.motion_velocity_share = 0.5;
  m.reset(s);
  m.observe(s, false, p);  // at rest
  for (int k = 1; k <= 20; ++k) {
    s.cx += 10;
    s.cy -= 4;
    m.observe(s, false, p);
    if (k == 1) {  // half of the first displacement
      EXPECT_NEAR(m.vx(), 5.0, 1e-12);
      EXPECT_NEAR(m.vy(), -2.0, 1e-12);
    }
  }
  const sht::AffineState on = m.predict(s, p);
  EXPECT_NEAR(on.cx - s.cx, 10.0, 1e-4);
  EXPECT_NEAR(on.cy - s.cy, -4.0, 1e-4);
  EXPECT_EQ(on.scale, s.scale);
  // A lost frame: at rest again, and the next displacement counts from the lost estimate.
  s.cx += 300;
  m.observe(s, true, p);
  EXPECT_EQ(m.vx(), 0.0);
  EXPECT_EQ(m.vy(), 0.0);
  s.cx += 6;
  m.observe(s, false, p);
  EXPECT_NEAR(m.vx(), 3.0, 1e-12);
}
