#include <cmath>
#include <cstring>
#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sht_tracker/warp.hpp"
#include "core/work_pool.hpp"

using sht::AffineState;

TEST(Warp, StateMatrixRoundTrip) {
  const double rotations[] = {0.0, 0.3, -1.2, 2.9};
  const double skews[] = {0.0, 0.05, -0.3, 0.7};
  const double aspects[] = {0.4, 1.0, 2.5};
  for (double r : rotations) {
    for (double k : skews) {
      for (double a : aspects) {
        AffineState s;
        s.cx = 120.5;
        s.cy = -7.25;
        s.rotation = r;
        s.scale = 1.7;
        s.aspect = a;
        s.skew = k;
        AffineState back;
        ASSERT_TRUE(sht::matrixToState(sht::stateToMatrix(s), &back));
        EXPECT_NEAR(back.cx, s.cx, 1e-9);
        EXPECT_NEAR(back.cy, s.cy, 1e-9);
        EXPECT_NEAR(back.scale, s.scale, 1e-9);
        EXPECT_NEAR(back.aspect, s.aspect, 1e-9);
        // With a = 1 the skew is undefined (A = s·R(θ)): only the matrix must come back.
        const cv::Matx23d m0 = sht::stateToMatrix(s), m1 = sht::stateToMatrix(back);
        EXPECT_LT(cv::norm(m0 - m1), 1e-9);
        if (a != 1.0) {
          EXPECT_NEAR(back.rotation, s.rotation, 1e-9) << "r=" << r << " k=" << k << " a=" << a;
          EXPECT_NEAR(back.skew, s.skew, 1e-9);
        }
      }
    }
  }
}

TEST(Warp, RejectsSingularMatrix) {
  AffineState back;
  EXPECT_FALSE(sht::matrixToState(cv::Matx23d(1, 2, 0, 2, 4, 0), &back));
  EXPECT_FALSE(sht::matrixToState(cv::Matx23d(NAN, 0, 0, 0, 1, 0), &back));
}

TEST(Warp, BoxCornersAndBack) {
  const cv::Rect2d box(10, 20, 64, 32);
  const AffineState s = sht::boxToState(box, 32);
  EXPECT_DOUBLE_EQ(s.scale, 2.0);
  EXPECT_DOUBLE_EQ(s.aspect, 0.5);
  const auto corners = sht::stateCorners(s, 32);
  EXPECT_NEAR(corners[0].x, 9.5, 1e-12);   // pixel-centre convention: box edge half a pixel out
  EXPECT_NEAR(corners[0].y, 19.5, 1e-12);
  EXPECT_NEAR(corners[2].x, 73.5, 1e-12);
  EXPECT_NEAR(corners[2].y, 51.5, 1e-12);
  const cv::Rect2d back = sht::stateBox(s, 32);
  EXPECT_NEAR(back.x, box.x, 1e-12);
  EXPECT_NEAR(back.y, box.y, 1e-12);
  EXPECT_NEAR(back.width, box.width, 1e-12);
  EXPECT_NEAR(back.height, box.height, 1e-12);
}

TEST(Warp, SamplesIdentityPatch) {
  // An image whose value is its x coordinate: the identity warp reproduces the crop exactly.
  cv::Mat img(64, 64, CV_32F);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) img.at<float>(y, x) = 0.01f * x + 0.001f * y;
  AffineState s = sht::boxToState(cv::Rect2d(8, 4, 32, 32), 32);
  Eigen::MatrixXf patches;
  sht::samplePatches(img, {s, s}, 32, &patches);
  ASSERT_EQ(patches.rows(), 1024);
  ASSERT_EQ(patches.cols(), 2);
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 32; ++j)
      EXPECT_NEAR(patches(i * 32 + j, 1), img.at<float>(4 + i, 8 + j), 1e-5);
}

TEST(Warp, MirrorPatchFlipsEachRowOfTheSampledPatch) {
  // The flipped sample of a crop is the sample of the crop flipped by cv::flip (about the
  // vertical axis), and flipping twice gives the patch back.
  cv::Mat img(64, 64, CV_32F);
  cv::RNG rng(3);
  rng.fill(img, cv::RNG::UNIFORM, 0.0, 1.0);
  const AffineState s = sht::boxToState(cv::Rect2d(8, 4, 32, 32), 32);
  Eigen::MatrixXf patches;
  sht::samplePatches(img, {s}, 32, &patches);
  const Eigen::VectorXf original = patches.col(0);
  sht::mirrorPatch(patches.col(0), 32);
  cv::Mat crop, flipped;
  img(cv::Rect(8, 4, 32, 32)).copyTo(crop);
  cv::flip(crop, flipped, 1);
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 32; ++j) EXPECT_NEAR(patches(i * 32 + j, 0), flipped.at<float>(i, j), 1e-5);
  sht::mirrorPatch(patches.col(0), 32);
  EXPECT_EQ((patches.col(0) - original).cwiseAbs().maxCoeff(), 0.0f);
  Eigen::VectorXf wrong(100);
  EXPECT_THROW(sht::mirrorPatch(wrong, 32), std::invalid_argument);
}

TEST(Warp, SamplesMoreRowsThanRemapTakesAtOnce) {
  // 1100 patches of 32 rows exceed cv::remap's SHRT_MAX row limit: sampled in batches.
  cv::Mat img(64, 64, CV_32F);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) img.at<float>(y, x) = 0.01f * x + 0.001f * y;
  const AffineState s = sht::boxToState(cv::Rect2d(8, 4, 32, 32), 32);
  std::vector<AffineState> states(1100, s);
  Eigen::MatrixXf patches;
  sht::samplePatches(img, states, 32, &patches);
  ASSERT_EQ(patches.cols(), 1100);
  EXPECT_NEAR(patches(5 * 32 + 7, 1099), img.at<float>(4 + 5, 8 + 7), 1e-5);
  EXPECT_NEAR(patches(5 * 32 + 7, 0), img.at<float>(4 + 5, 8 + 7), 1e-5);
  cv::Mat bgr(64, 64, CV_8UC3, cv::Scalar(10, 20, 30)), stacked;
  sht::sampleColourPatches(bgr, states, 32, &stacked);
  EXPECT_EQ(stacked.rows, 1100 * 32);
  EXPECT_EQ(stacked.at<cv::Vec3b>(stacked.rows - 1, 31), cv::Vec3b(10, 20, 30));
}

TEST(Warp, OutsideSamplesTakeTheOutsideValue) {
  // A box whose left half hangs out of the image: those samples are kOutsideGrey, the others
  // the image (no border replication).
  cv::Mat img(64, 64, CV_32F, cv::Scalar(0.25f));
  const AffineState s = sht::boxToState(cv::Rect2d(-16, 8, 32, 32), 32);
  Eigen::MatrixXf patches;
  sht::samplePatches(img, {s}, 32, &patches);
  EXPECT_FLOAT_EQ(patches(5 * 32 + 3, 0), sht::kOutsideGrey);    // x = -13
  EXPECT_FLOAT_EQ(patches(5 * 32 + 20, 0), 0.25f);              // x = 4
  int outside = 0;
  for (int i = 0; i < patches.rows(); ++i) outside += patches(i, 0) < 0.0f;
  EXPECT_GE(outside, 15 * 32);  // columns x ≤ -1 (the column at x = -0.5 blends)
  EXPECT_LE(outside, 17 * 32);
}

namespace {
// cv::remap's output for the same inputs, the reference of remapLinear32f.
cv::Mat remapReference(const cv::Mat& src, const cv::Mat& map, float border) {
  cv::Mat out;
  cv::remap(src, out, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar(border));
  return out;
}
bool sameBits(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int r = 0; r < a.rows; ++r) {
    if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}
// n random states of a 320x240 frame: patches inside, across and outside it.
std::vector<AffineState> randomStates(int n, cv::RNG* rng) {
  std::vector<AffineState> states(static_cast<size_t>(n));
  for (AffineState& s : states) {
    s.cx = rng->uniform(-40.0, 360.0);
    s.cy = rng->uniform(-40.0, 280.0);
    s.scale = rng->uniform(0.3, 3.0);
    s.aspect = rng->uniform(0.5, 2.0);
    s.rotation = rng->uniform(-0.5, 0.5);
    s.skew = rng->uniform(-0.2, 0.2);
  }
  return states;
}
}  // namespace

TEST(Warp, RemapLinearEqualsCvRemapBitForBit) {
  // Random images (a view with a row step wider than its width among them) and random grids
  // over and beyond them (samples inside, on the last row and column, straddling the border,
  // far outside, beyond the short range of cv::remap's fixed-point grid, NaN).
  cv::RNG rng(20);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = rng.uniform(2, 90), h = rng.uniform(2, 70);
    cv::Mat whole(h + 3, w + 5, CV_32F);
    rng.fill(whole, cv::RNG::UNIFORM, -2.0, 2.0);
    const cv::Mat src = trial % 2 ? whole(cv::Rect(2, 1, w, h)) : whole.clone();
    cv::Mat map(rng.uniform(1, 40), rng.uniform(1, 70), CV_32FC2);
    for (int r = 0; r < map.rows; ++r) {
      for (int c = 0; c < map.cols; ++c) {
        cv::Vec2f& p = map.at<cv::Vec2f>(r, c);
        // Every fourth trial samples inside the image only: whole vectors of 16 take the
        // SIMD path (the others mostly the scalar one).
        const int kind = trial % 4 == 0 ? -1 : rng.uniform(0, 20);
        if (kind < 0) {
          p = cv::Vec2f(rng.uniform(0.0f, w - 1.01f), rng.uniform(0.0f, h - 1.01f));
        } else if (kind < 14) {
          p = cv::Vec2f(rng.uniform(-1.5f, w + 0.5f), rng.uniform(-1.5f, h + 0.5f));
        } else if (kind < 16) {  // on the 1/64 grid: rounding ties to even
          p = cv::Vec2f(rng.uniform(-128, 64 * w + 128) / 64.0f,
                        rng.uniform(-128, 64 * h + 128) / 64.0f);
        } else if (kind < 18) {
          p = cv::Vec2f(rng.uniform(-5e4f, 5e4f), rng.uniform(-5e4f, 5e4f));
        } else if (kind < 19) {
          p = cv::Vec2f(w - 1.0f, h - 1.0f);
        } else {
          p = cv::Vec2f(std::nanf(""), rng.uniform(0.0f, h - 1.0f));
        }
      }
    }
    const float border = trial % 3 ? sht::kOutsideGrey : 0.75f;
    cv::Mat out;
    sht::remapLinear32f(src, map, border, &out);
    ASSERT_TRUE(sameBits(out, remapReference(src, map, border))) << "trial " << trial;
  }
}

TEST(Warp, SamplePatchesEqualsCvRemapOfTheirGrid) {
  // 300 affine patches around a 320x240 frame, some partly or wholly outside: every value is
  // cv::remap's on the grid of stateToMatrix.
  cv::RNG rng(7);
  cv::Mat img(240, 320, CV_32F);
  rng.fill(img, cv::RNG::UNIFORM, 0.0, 1.0);
  std::vector<AffineState> states(300);
  for (AffineState& s : states) {
    s.cx = rng.uniform(-20.0, 340.0);
    s.cy = rng.uniform(-20.0, 260.0);
    s.scale = rng.uniform(0.3, 3.0);
    s.aspect = rng.uniform(0.5, 2.0);
    s.rotation = rng.uniform(-0.5, 0.5);
    s.skew = rng.uniform(-0.2, 0.2);
  }
  const int side = 32;
  Eigen::MatrixXf patches;
  sht::samplePatches(img, states, side, &patches);
  const double half = (side - 1) / 2.0;
  for (size_t k = 0; k < states.size(); ++k) {
    const cv::Matx23d m = sht::stateToMatrix(states[k]);
    cv::Mat map(side, side, CV_32FC2);
    for (int i = 0; i < side; ++i) {
      for (int j = 0; j < side; ++j) {
        map.at<cv::Vec2f>(i, j) =
            cv::Vec2f(static_cast<float>(m(0, 0) * (j - half) + (m(0, 1) * (i - half) + m(0, 2))),
                      static_cast<float>(m(1, 0) * (j - half) + (m(1, 1) * (i - half) + m(1, 2))));
      }
    }
    const cv::Mat expected = remapReference(img, map, sht::kOutsideGrey);
    const cv::Mat got(side, side, CV_32F, patches.col(static_cast<Eigen::Index>(k)).data());
    // The grid is recomputed here, so its last bit may differ from samplePatches' (fused
    // multiply-adds): compared to within a 1/32-pixel step of the remap grid.
    double worst = 0.0;
    for (int i = 0; i < side; ++i) {
      for (int j = 0; j < side; ++j) {
        worst = std::max(worst, std::abs(double(got.at<float>(i, j)) - expected.at<float>(i, j)));
      }
    }
    EXPECT_LT(worst, 0.1) << "state " << k;
  }
}

TEST(Warp, SamplePatchesWithAPoolEqualTheSerialCallBitForBit) {
  // Chunks of states on 1-3 threads, state counts not a multiple of the thread count, patches
  // inside, across and outside the frame: every value equals the serial call's (memcmp).
  cv::RNG rng(17);
  cv::Mat img(240, 320, CV_32F);
  rng.fill(img, cv::RNG::UNIFORM, 0.0, 1.0);
  sht::detail::WorkPool pools[] = {sht::detail::WorkPool(1), sht::detail::WorkPool(2),
                                   sht::detail::WorkPool(3)};
  for (int n : {1, 2, 5, 64, 301, 600}) {
    const std::vector<AffineState> states = randomStates(n, &rng);
    for (int side : {32, 13}) {
      Eigen::MatrixXf serial;
      sht::samplePatches(img, states, side, &serial);
      for (auto& pool : pools) {
        Eigen::MatrixXf split;
        cv::Mat buffer;
        sht::samplePatches(img, states, side, &split, &buffer, &pool);
        ASSERT_EQ(split.rows(), serial.rows());
        ASSERT_EQ(split.cols(), serial.cols());
        EXPECT_EQ(std::memcmp(split.data(), serial.data(), sizeof(float) * serial.size()), 0)
            << "n " << n << " side " << side << " threads " << pool.size();
      }
    }
  }
}

TEST(Warp, SampleColourPatchesWithAPoolEqualTheSerialCallBitForBit) {
  cv::RNG rng(19);
  cv::Mat img(240, 320, CV_8UC3);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  sht::detail::WorkPool pools[] = {sht::detail::WorkPool(1), sht::detail::WorkPool(2),
                                   sht::detail::WorkPool(3)};
  for (int n : {1, 2, 5, 70, 301}) {
    const std::vector<AffineState> states = randomStates(n, &rng);
    for (int side : {16, 11}) {
      cv::Mat serial;
      sht::sampleColourPatches(img, states, side, &serial);
      for (auto& pool : pools) {
        cv::Mat split;
        sht::sampleColourPatches(img, states, side, &split, &pool);
        ASSERT_EQ(split.size(), serial.size());
        ASSERT_EQ(split.type(), serial.type());
        EXPECT_EQ(cv::norm(split, serial, cv::NORM_INF), 0.0)
            << "n " << n << " side " << side << " threads " << pool.size();
      }
    }
  }
}
