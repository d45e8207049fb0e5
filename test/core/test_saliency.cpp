// Tests of the steerable pyramid and the saliency-guided global search (paper §III).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "sht_tracker/geometry.hpp"
#include "sht_tracker/saliency.hpp"
#include "sht_tracker/steerable_pyramid.hpp"
#include "core/work_pool.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

cv::Mat randomImage(cv::Size size, unsigned seed) {
  cv::Mat image(size, CV_32F);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0.0, 1.0);
  return image;
}

// Energy of a band in image units (a band on a grid of m samples stands for N/m image pixels),
// so that a tight frame's band energies add up to the image energy.
double bandEnergy(const cv::Mat& band, cv::Size image_size) {
  const double ratio = static_cast<double>(image_size.area()) / band.size().area();
  return ratio * cv::norm(band, cv::NORM_L2SQR);
}

// A cosine grating with integer frequency (u, v) cycles per image: exactly periodic.
cv::Mat grating(cv::Size size, int u, int v) {
  cv::Mat image(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      image.at<float>(y, x) = static_cast<float>(std::cos(
          2.0 * kPi *
          (static_cast<double>(u) * x / size.width + static_cast<double>(v) * y / size.height)));
    }
  }
  return image;
}

}  // namespace

// ---------------------------------------------------------------- steerable pyramid ----------

TEST(SteerablePyramid, BandLayoutAndSizes) {
  sht::SteerablePyramid pyramid;
  pyramid.build(cv::Size(200, 200), 3, 4);
  EXPECT_EQ(pyramid.numBands(), 14);
  EXPECT_EQ(pyramid.bandIndex(0, 0), 1);
  EXPECT_EQ(pyramid.bandIndex(2, 3), 12);
  EXPECT_EQ(pyramid.bandSize(0), cv::Size(200, 200));
  EXPECT_EQ(pyramid.bandSize(pyramid.bandIndex(0, 2)), cv::Size(200, 200));
  EXPECT_EQ(pyramid.bandSize(pyramid.bandIndex(1, 0)), cv::Size(100, 100));
  EXPECT_EQ(pyramid.bandSize(pyramid.bandIndex(2, 1)), cv::Size(50, 50));
  EXPECT_EQ(pyramid.bandSize(13), cv::Size(50, 50));
  std::vector<cv::Mat> bands;
  pyramid.decompose(randomImage(cv::Size(200, 200), 3), &bands);
  ASSERT_EQ(bands.size(), 14u);
  for (int b = 0; b < 14; ++b) {
    EXPECT_EQ(bands[static_cast<size_t>(b)].size(), pyramid.bandSize(b)) << "band " << b;
    EXPECT_EQ(bands[static_cast<size_t>(b)].type(), CV_32FC1);
  }
  pyramid.decompose(randomImage(cv::Size(200, 200), 3), &bands, false);
  EXPECT_EQ(bands.size(), 13u);
}

TEST(SteerablePyramid, ReconstructsRandomImages) {
  for (const cv::Size size : {cv::Size(200, 200), cv::Size(97, 64), cv::Size(33, 51)}) {
    sht::SteerablePyramid pyramid;
    pyramid.build(size, 3, 4);
    const cv::Mat image = randomImage(size, 11);
    std::vector<cv::Mat> bands;
    pyramid.decompose(image, &bands);
    const cv::Mat back = pyramid.reconstruct(bands);
    ASSERT_EQ(back.size(), size);
    const double err = cv::norm(back, image, cv::NORM_INF) / cv::norm(image, cv::NORM_INF);
    EXPECT_LT(err, 1e-4) << size;
    // Tight frame (Parseval): the band energies add up to the image energy.
    double energy = 0.0;
    for (const cv::Mat& band : bands) energy += bandEnergy(band, size);
    EXPECT_NEAR(energy / cv::norm(image, cv::NORM_L2SQR), 1.0, 1e-4) << size;
  }
}

TEST(SteerablePyramid, RealTransformPathEqualsComplexReference) {
  // decompose filters every band in OpenCV's packed CCS layout (the full grid by a real or
  // purely imaginary factor, the coarse scales on CCS crops); the reference here is the plain
  // complex route: full complex dft, crop the four corner blocks, multiply by the complex mask,
  // real part of the inverse. Odd sides exercise the CCS layouts without a Nyquist column or
  // row; 4 orientations give imaginary oriented masks ((−i)^3), 3 real ones ((−i)^2), 2 again
  // imaginary.
  for (const int orientations : {4, 3, 2}) {
    for (const cv::Size size : {cv::Size(200, 200), cv::Size(97, 64), cv::Size(33, 51)}) {
      SCOPED_TRACE(testing::Message() << orientations << " orientations");
      sht::SteerablePyramid pyramid;
      pyramid.build(size, 3, orientations);
      const cv::Mat image = randomImage(size, 21);
      std::vector<cv::Mat> bands;
      pyramid.decompose(image, &bands);
      cv::Mat spectrum;
      cv::dft(image, spectrum, cv::DFT_COMPLEX_OUTPUT);
      for (int b = 0; b < pyramid.numBands(); ++b) {
        const cv::Size grid = pyramid.bandSize(b);
        cv::Mat cropped(grid, CV_32FC2);
        for (int iy = 0; iy < grid.height; ++iy) {
          const int v = iy < (grid.height + 1) / 2 ? iy : iy - grid.height;
          for (int ix = 0; ix < grid.width; ++ix) {
            const int u = ix < (grid.width + 1) / 2 ? ix : ix - grid.width;
            cropped.at<cv::Vec2f>(iy, ix) = spectrum.at<cv::Vec2f>((v + size.height) % size.height,
                                                                   (u + size.width) % size.width);
          }
        }
        cv::Mat product, complex_band, parts[2];
        cv::mulSpectrums(cropped, pyramid.mask(b), product, 0);
        cv::dft(product, complex_band, cv::DFT_INVERSE);
        cv::split(complex_band, parts);
        const double scale = cv::norm(parts[0], cv::NORM_INF);
        ASSERT_GT(scale, 0.0);
        EXPECT_LT(cv::norm(bands[static_cast<size_t>(b)], parts[0], cv::NORM_INF) / scale, 1e-5)
            << size << " band " << b;
      }
    }
  }
}

TEST(SteerablePyramid, ReconstructionNeedsEveryBand) {
  // Dropping the high-pass residual of white noise must lose a sizeable share of it: guards
  // against a synthesis that ignores its input bands.
  sht::SteerablePyramid pyramid;
  pyramid.build(cv::Size(64, 64), 3, 4);
  const cv::Mat image = randomImage(cv::Size(64, 64), 5);
  std::vector<cv::Mat> bands;
  pyramid.decompose(image, &bands);
  bands[0].setTo(0);
  const double err =
      cv::norm(pyramid.reconstruct(bands), image, cv::NORM_L2) / cv::norm(image, cv::NORM_L2);
  EXPECT_GT(err, 0.2);
}

TEST(SteerablePyramid, OrientationAndScaleSelectivity) {
  // A grating at radius r = 2^−(j+1) of Nyquist and angle πk/4 lies where scale j's radial
  // mask is 1 and every other radial mask 0; the cos³ angular masks then give band (j, k)
  // cos⁶(0)/Σ = 0.8 of the energy and its two neighbours 0.1 each.
  const cv::Size size(200, 200);
  sht::SteerablePyramid pyramid;
  pyramid.build(size, 3, 4);
  const int radius_index[3] = {50, 25, 12};  // |(u, v)| ≈ n·r/2 for r = 0.5, 0.25, 0.125
  for (int scale = 0; scale < 3; ++scale) {
    for (int k = 0; k < 4; ++k) {
      const double angle = kPi * k / 4.0;
      const int u = static_cast<int>(std::lround(radius_index[scale] * std::cos(angle)));
      const int v = static_cast<int>(std::lround(radius_index[scale] * std::sin(angle)));
      const cv::Mat image = grating(size, u, v);
      std::vector<cv::Mat> bands;
      pyramid.decompose(image, &bands);
      double total = 0.0;
      std::vector<double> energy;
      for (const cv::Mat& band : bands) {
        energy.push_back(bandEnergy(band, size));
        total += energy.back();
      }
      const int expected = pyramid.bandIndex(scale, k);
      const double share = energy[static_cast<size_t>(expected)] / total;
      EXPECT_GT(share, 0.7) << "scale " << scale << " orientation " << k;
      for (int b = 0; b < pyramid.numBands(); ++b) {
        if (b != expected) {
          EXPECT_LT(energy[static_cast<size_t>(b)], energy[static_cast<size_t>(expected)])
              << "band " << b << " vs " << expected;
        }
      }
      // Orientation k ± 2 (perpendicular) gets cos⁶(90°) = 0.
      const int perpendicular = pyramid.bandIndex(scale, (k + 2) % 4);
      EXPECT_LT(energy[static_cast<size_t>(perpendicular)] / total, 0.02);
    }
  }
}

TEST(SteerablePyramid, CroppedBandsAreInRegisterWithTheImage) {
  // A wide Gaussian (σ = 20 px) lies inside the low-pass residual's flat pass band, so the
  // residual on its cropped grid must equal the Gaussian sampled at the centre-aligned
  // positions (k + 0.5)·n/m − 0.5 (the convention cv::resize uses). With 2 scales the residual
  // sits on the scale-1 grid (100²), with 3 on the scale-2 grid (50²).
  const cv::Size size(200, 200);
  const double cx = 97.3, cy = 104.6, sigma = 20.0;
  cv::Mat image(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      image.at<float>(y, x) = static_cast<float>(
          std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2.0 * sigma * sigma)));
    }
  }
  for (int scales : {2, 3}) {
    sht::SteerablePyramid pyramid;
    pyramid.build(size, scales, 4);
    std::vector<cv::Mat> bands;
    pyramid.decompose(image, &bands);
    const cv::Mat& low = bands.back();
    ASSERT_EQ(low.cols, 200 >> (scales - 1));
    const double step = static_cast<double>(size.width) / low.cols;
    double worst = 0.0;
    for (int k = 0; k < low.rows; ++k) {
      for (int l = 0; l < low.cols; ++l) {
        const double x = (l + 0.5) * step - 0.5, y = (k + 0.5) * step - 0.5;
        const double expected =
            std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2.0 * sigma * sigma));
        worst = std::max(worst, std::abs(low.at<float>(k, l) - expected));
      }
    }
    EXPECT_LT(worst, 1e-3) << scales << " scales";
  }
}

TEST(SteerablePyramid, BandsWithAPoolEqualTheSerialCallBitForBit) {
  // With a pool the bands' inverse transforms are dealt to its threads by grid size: for 1-3
  // threads, with and without the low-pass residual, several sizes and band counts, every band
  // equals the serial call's (memcmp of equal sizes).
  sht::detail::WorkPool pools[] = {sht::detail::WorkPool(1), sht::detail::WorkPool(2),
                                   sht::detail::WorkPool(3)};
  const int shapes[][4] = {{200, 200, 3, 4}, {96, 64, 2, 3}, {64, 64, 3, 1}};
  for (const auto& shape : shapes) {
    sht::SteerablePyramid pyramid;
    pyramid.build(cv::Size(shape[0], shape[1]), shape[2], shape[3]);
    const cv::Mat image = randomImage(cv::Size(shape[0], shape[1]), 5);
    for (bool lowpass : {true, false}) {
      std::vector<cv::Mat> serial, split;
      pyramid.decompose(image, &serial, lowpass);
      for (auto& pool : pools) {
        for (int repeat = 0; repeat < 2; ++repeat) {
          pyramid.decompose(image, &split, lowpass, &pool);
          ASSERT_EQ(split.size(), serial.size());
          for (size_t b = 0; b < serial.size(); ++b) {
            ASSERT_EQ(split[b].size(), serial[b].size()) << "band " << b;
            ASSERT_EQ(split[b].type(), serial[b].type());
            ASSERT_TRUE(split[b].isContinuous() && serial[b].isContinuous());
            EXPECT_EQ(std::memcmp(split[b].data, serial[b].data, serial[b].total() * serial[b].elemSize()), 0)
                << "band " << b << " threads " << pool.size();
          }
        }
      }
    }
  }
}

TEST(SteerablePyramid, RejectsBadArguments) {
  sht::SteerablePyramid pyramid;
  EXPECT_THROW(pyramid.build(cv::Size(8, 200), 3, 4), std::invalid_argument);
  EXPECT_THROW(pyramid.build(cv::Size(200, 200), 0, 4), std::invalid_argument);
  EXPECT_THROW(pyramid.build(cv::Size(200, 200), 3, 0), std::invalid_argument);
  std::vector<cv::Mat> bands;
  EXPECT_THROW(pyramid.decompose(cv::Mat::zeros(200, 200, CV_32F), &bands), std::invalid_argument);
  pyramid.build(cv::Size(64, 64), 3, 4);
  EXPECT_THROW(pyramid.decompose(cv::Mat::zeros(63, 64, CV_32F), &bands), std::invalid_argument);
  EXPECT_THROW(pyramid.decompose(cv::Mat::zeros(64, 64, CV_8U), &bands), std::invalid_argument);
}

// ---------------------------------------------------------------- saliency search ------------

namespace {

// A plain frame with one filled disc.
cv::Mat discFrame(cv::Size size, cv::Scalar background, cv::Scalar disc, cv::Point2d centre,
                  double radius, int type = CV_8UC3) {
  cv::Mat frame(size, type, background);
  // Sub-pixel centre via the shift argument of cv::circle (4 fractional bits).
  cv::circle(frame,
             cv::Point(static_cast<int>(std::lround(centre.x * 16)),
                       static_cast<int>(std::lround(centre.y * 16))),
             static_cast<int>(std::lround(radius * 16)), disc, cv::FILLED, cv::LINE_AA, 4);
  return frame;
}

sht::AffineState boxState(cv::Point2d centre, double width, double height, int template_size) {
  sht::AffineState s;
  s.cx = centre.x;
  s.cy = centre.y;
  s.scale = width / template_size;
  s.aspect = height / width;
  return s;
}

Eigen::MatrixXf randomMaps(int pixels, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Eigen::MatrixXf f(pixels, sht::SaliencySearch::kNumMaps);
  for (Eigen::Index i = 0; i < f.size(); ++i) f.data()[i] = normal(rng);
  return f;
}

}  // namespace

TEST(SaliencySearch, RidgeRecoversKnownCombination) {
  const int side = 60;
  sht::SaliencySearch search;
  search.setFeatures(randomMaps(side * side, 21), side);
  Eigen::VectorXf w_true(sht::SaliencySearch::kNumMaps);
  for (int i = 0; i < w_true.size(); ++i) w_true(i) = 0.1f * (i - 9);
  const Eigen::VectorXf target = search.features() * w_true;
  search.learnWeightsFromTarget(target, 1e-6);
  ASSERT_TRUE(search.hasWeights());
  EXPECT_LT((search.weights() - w_true).cwiseAbs().maxCoeff(), 1e-4);
  // A large λ shrinks the weights towards 0: the ridge term is really there.
  search.learnWeightsFromTarget(target, 1e6);
  EXPECT_LT(search.weights().norm(), 0.5 * w_true.norm());
}

TEST(SaliencySearch, RidgeKeepsAllZeroMapsWellPosed) {
  // Grey frames give all-zero colour maps: FᵀF is singular there, λS keeps the solve finite and
  // those weights at exactly 0.
  const int side = 40;
  Eigen::MatrixXf f = randomMaps(side * side, 4);
  for (int k = 13; k < 19; ++k) {
    if (k != sht::SaliencySearch::kIntensityMap) f.col(k).setZero();
  }
  sht::SaliencySearch search;
  search.setFeatures(f, side);
  Eigen::VectorXf w_true = Eigen::VectorXf::Zero(19);
  w_true(2) = 1.0f;
  w_true(sht::SaliencySearch::kIntensityMap) = -0.5f;
  search.learnWeightsFromTarget(search.features() * w_true, 0.05);
  ASSERT_TRUE(search.weights().allFinite());
  for (int k = 13; k < 19; ++k) {
    if (k != sht::SaliencySearch::kIntensityMap) {
      EXPECT_EQ(search.weights()(k), 0.0f);
    }
  }
  EXPECT_NEAR(search.weights()(2), 1.0f, 1e-3);
  EXPECT_NEAR(search.weights()(sht::SaliencySearch::kIntensityMap), -0.5f, 1e-3);
}

TEST(SaliencySearch, LearnWeightsUsesTheBoxInMapCoordinates) {
  // Map 5 is exactly the indicator of the box (a 320×240 frame seen through a 100² map), the
  // others are noise: the box regression must put its weight on map 5.
  const int side = 100;
  const cv::Size frame(320, 240);
  const int t = 32;
  // Box: x ∈ [64, 128) image pixels → map pixels whose centre maps inside.
  const sht::AffineState target = boxState(cv::Point2d(95.5, 119.5), 64, 48, t);
  sht::SaliencySearch search;
  Eigen::MatrixXf f = 0.01f * randomMaps(side * side, 8);
  f.col(5).setZero();
  int inside = 0;
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const double ix = (x + 0.5) * frame.width / side - 0.5;
      const double iy = (y + 0.5) * frame.height / side - 0.5;
      if (ix >= 63.5 && ix <= 127.5 && iy >= 95.5 && iy <= 143.5) {
        f(y * side + x, 5) = 1.0f;
        ++inside;
      }
    }
  }
  ASSERT_GT(inside, 100);
  search.setFeatures(f, side);
  sht::Params params;
  params.saliency_lambda = 1e-6;
  search.learnWeights(target, t, frame, params);
  ASSERT_TRUE(search.hasWeights());
  EXPECT_NEAR(search.weights()(5), 1.0f, 1e-3);
  for (int k = 0; k < 19; ++k) {
    if (k != 5) {
      EXPECT_LT(std::abs(search.weights()(k)), 1e-3f) << "map " << k;
    }
  }
}

TEST(SaliencySearch, LearnWeightsIgnoresBoxesOutsideTheMap) {
  sht::SaliencySearch search;
  search.setFeatures(randomMaps(50 * 50, 2), 50);
  sht::Params params;
  search.learnWeights(boxState(cv::Point2d(-500, -500), 20, 20, 32), 32, cv::Size(100, 100),
                      params);
  EXPECT_FALSE(search.hasWeights());
  EXPECT_TRUE(search.findCandidates(sht::AffineState(), cv::Size(100, 100), params).empty());
  EXPECT_THROW(search.learnWeights(sht::AffineState(), 0, cv::Size(100, 100), params),
               std::invalid_argument);
  EXPECT_THROW(search.learnWeightsFromTarget(Eigen::VectorXf::Zero(10), 0.05),
               std::invalid_argument);
  EXPECT_THROW(search.setFeatures(randomMaps(50 * 50, 2), 49), std::invalid_argument);
}

TEST(SaliencySearch, ResetForgetsTheTarget) {
  sht::Params params;
  params.saliency_size = 64;
  sht::SaliencySearch search;
  cv::Mat frame(100, 120, CV_8UC3, cv::Scalar(50, 60, 70));
  cv::circle(frame, cv::Point(40, 50), 10, cv::Scalar(200, 220, 240), cv::FILLED);
  search.computeFeatures(frame, params);
  search.learnWeights(boxState(cv::Point2d(40, 50), 20, 20, 32), 32, frame.size(), params);
  ASSERT_TRUE(search.hasWeights());
  ASSERT_FALSE(search.findCandidates(sht::AffineState(), frame.size(), params).empty());
  search.reset();
  EXPECT_FALSE(search.hasWeights());
  EXPECT_EQ(search.weights().norm(), 0.0f);
  EXPECT_TRUE(search.findCandidates(sht::AffineState(), frame.size(), params).empty());
  // Still usable afterwards.
  search.computeFeatures(frame, params);
  search.learnWeights(boxState(cv::Point2d(40, 50), 20, 20, 32), 32, frame.size(), params);
  EXPECT_FALSE(search.findCandidates(sht::AffineState(), frame.size(), params).empty());
}

TEST(SaliencySearch, DistancePriorDecreasesWithDistanceAndPenalty) {
  const cv::Size size(200, 200);
  const cv::Point2d centre(60, 140);
  const cv::Mat c2 = sht::SaliencySearch::distancePrior(size, centre, 2.0);
  const cv::Mat c5 = sht::SaliencySearch::distancePrior(size, centre, 5.0);
  ASSERT_EQ(c2.size(), size);
  ASSERT_EQ(c2.type(), CV_32F);
  EXPECT_FLOAT_EQ(c2.at<float>(140, 60), 1.0f);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(c2, &lo, &hi);
  EXPECT_FLOAT_EQ(static_cast<float>(hi), 1.0f);
  EXPECT_NEAR(lo, std::exp(-2.0), 1e-6);  // farthest pixel: corner (199, 0)
  EXPECT_NEAR(c2.at<float>(0, 199), std::exp(-2.0), 1e-6);
  // Monotone along rays from the centre, and never stronger for the smaller δs.
  for (const cv::Point2i dir :
       {cv::Point2i(1, 0), cv::Point2i(0, -1), cv::Point2i(1, -1), cv::Point2i(-1, 1)}) {
    float previous = 2.0f;
    for (int step = 0;; ++step) {
      const int x = 60 + dir.x * step, y = 140 + dir.y * step;
      if (x < 0 || y < 0 || x >= 200 || y >= 200) break;
      const float value = c2.at<float>(y, x);
      EXPECT_LT(value, previous);
      previous = value;
      if (step > 0) {
        EXPECT_LT(c5.at<float>(y, x), value);
      }
    }
  }
  // δs = 0: no penalty.
  const cv::Mat c0 = sht::SaliencySearch::distancePrior(size, centre, 0.0);
  EXPECT_EQ(cv::countNonZero(c0 != 1.0f), 0);
}

TEST(SaliencySearch, RegionsLargestFirstInImageCoordinates) {
  // A hand-made saliency map in map 0 (weight 1): a big square, a smaller disc and a speck
  // below σs. Frame 400×300 seen through a 100² map.
  const int side = 100;
  const cv::Size frame(400, 300);
  cv::Mat map = cv::Mat::zeros(side, side, CV_32F);
  map(cv::Rect(10, 10, 20, 20)).setTo(1.0f);               // area 400, centroid (19.5, 19.5)
  cv::circle(map, cv::Point(70, 60), 6, 0.9, cv::FILLED);  // area ~113, centroid (70, 60)
  map.at<float>(90, 10) = 1.0f;                            // area 1 < σs
  Eigen::MatrixXf f = Eigen::MatrixXf::Zero(side * side, 19);
  std::copy(map.ptr<float>(), map.ptr<float>() + side * side, f.col(0).data());
  sht::SaliencySearch search;
  search.setFeatures(f, side);
  Eigen::VectorXf w = Eigen::VectorXf::Zero(19);
  w(0) = 1.0f;
  search.setWeights(w);
  sht::Params params;
  params.distance_penalty = 0.0;
  params.binarize_threshold = 0.5;
  params.min_region_area = 20;
  params.max_candidates = 8;
  const std::vector<cv::Point2d> c = search.findCandidates(sht::AffineState(), frame, params);
  ASSERT_EQ(c.size(), 2u);
  // Map (19.5, 19.5) → image ((19.5 + 0.5)·4 − 0.5, (19.5 + 0.5)·3 − 0.5).
  EXPECT_NEAR(c[0].x, 79.5, 1e-9);
  EXPECT_NEAR(c[0].y, 59.5, 1e-9);
  EXPECT_NEAR(c[1].x, 70.5 * 4 - 0.5, 1e-6);
  EXPECT_NEAR(c[1].y, 60.5 * 3 - 0.5, 1e-6);
  ASSERT_EQ(search.binaryMap().type(), CV_8U);
  EXPECT_EQ(search.binaryMap().at<uchar>(20, 20), 255);
  EXPECT_EQ(search.binaryMap().at<uchar>(50, 50), 0);
  EXPECT_EQ(search.saliencyMap().type(), CV_32F);
  // At most max_candidates, largest kept.
  params.max_candidates = 1;
  const std::vector<cv::Point2d> one = search.findCandidates(sht::AffineState(), frame, params);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one[0].x, 79.5, 1e-9);
  // A strong prior around the disc suppresses the square (threshold relative to the max).
  params.max_candidates = 8;
  params.distance_penalty = 8.0;
  sht::AffineState last;
  last.cx = 70.5 * 4 - 0.5;
  last.cy = 60.5 * 3 - 0.5;
  const std::vector<cv::Point2d> near = search.findCandidates(last, frame, params);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_NEAR(near[0].x, last.cx, 1e-6);
  // An all-negative map gives no candidate.
  search.setWeights(-w);
  EXPECT_TRUE(search.findCandidates(last, frame, params).empty());
  EXPECT_EQ(cv::countNonZero(search.binaryMap()), 0);
}

TEST(SaliencySearch, FindsMovedSkinDiscInColourFrame) {
  // Weights learnt on a frame with a skin-coloured disc; the disc then jumps far away.
  const cv::Size size(320, 240);
  const cv::Scalar background(90, 140, 60);  // BGR: green-grey
  const cv::Scalar skin(120, 150, 215);      // BGR of a light skin tone
  const double radius = 18.0;
  const int t = 32;
  sht::Params params;
  sht::SaliencySearch search;
  const cv::Point2d first(80.0, 70.0);
  search.computeFeatures(discFrame(size, background, skin, first, radius), params);
  search.learnWeights(boxState(first, 2 * radius, 2 * radius, t), t, size, params);
  ASSERT_TRUE(search.hasWeights());
  // The skin map carries the target and gets a positive weight.
  EXPECT_GT(search.weights()(sht::SaliencySearch::kSkinMap), 0.0f);
  const cv::Point2d second(231.3, 168.6);
  search.computeFeatures(discFrame(size, background, skin, second, radius), params);
  const std::vector<cv::Point2d> c =
      search.findCandidates(boxState(first, 2 * radius, 2 * radius, t), size, params);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].x, second.x, 2.0);
  EXPECT_NEAR(c[0].y, second.y, 2.0);
}

TEST(SaliencySearch, GreyFramesWork) {
  // Grey frames: the colour and skin maps are zero, the intensity map and the subbands carry
  // the target. The uniform disc gives a flat-topped S'; the distance prior tilts it towards
  // the last centre, which moves the region's centroid by up to ~2 px that way (with δs = 0
  // the centroid is within 0.5 px), hence the 3 px tolerance here.
  const cv::Size size(300, 200);
  const int t = 32;
  sht::Params params;
  sht::SaliencySearch search;
  const cv::Point2d first(70.0, 60.0), second(210.4, 140.7);
  const double radius = 15.0;
  search.computeFeatures(discFrame(size, cv::Scalar(40), cv::Scalar(220), first, radius, CV_8UC1),
                         params);
  const Eigen::MatrixXf& f = search.features();
  ASSERT_EQ(f.rows(), params.saliency_size * params.saliency_size);
  for (int k = sht::SaliencySearch::kFirstColourMap; k < 19; ++k) {
    if (k == sht::SaliencySearch::kIntensityMap) {
      EXPECT_GT(f.col(k).cwiseAbs().maxCoeff(), 0.5f);
    } else {
      EXPECT_EQ(f.col(k).cwiseAbs().maxCoeff(), 0.0f) << "map " << k;
    }
  }
  search.learnWeights(boxState(first, 2 * radius, 2 * radius, t), t, size, params);
  ASSERT_TRUE(search.hasWeights());
  ASSERT_TRUE(search.weights().allFinite());
  search.computeFeatures(discFrame(size, cv::Scalar(40), cv::Scalar(220), second, radius, CV_8UC1),
                         params);
  const std::vector<cv::Point2d> c =
      search.findCandidates(boxState(first, 2 * radius, 2 * radius, t), size, params);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].x, second.x, 3.0);
  EXPECT_NEAR(c[0].y, second.y, 3.0);
  params.distance_penalty = 0.0;
  const std::vector<cv::Point2d> flat =
      search.findCandidates(boxState(first, 2 * radius, 2 * radius, t), size, params);
  ASSERT_EQ(flat.size(), 1u);
  EXPECT_NEAR(flat[0].x, second.x, 1.0);
  EXPECT_NEAR(flat[0].y, second.y, 1.0);
}

TEST(SaliencySearch, FeaturesAreNormalised) {
  sht::Params params;
  params.saliency_size = 64;
  sht::SaliencySearch search;
  cv::Mat frame(120, 160, CV_8UC3);
  cv::RNG rng(9);
  rng.fill(frame, cv::RNG::UNIFORM, 0, 256);
  search.computeFeatures(frame, params);
  const Eigen::MatrixXf& f = search.features();
  ASSERT_EQ(f.rows(), 64 * 64);
  ASSERT_EQ(f.cols(), 19);
  for (int k = 0; k < 19; ++k) {
    const double mean = f.col(k).cast<double>().mean();
    const double var = (f.col(k).cast<double>().array() - mean).square().mean();
    EXPECT_NEAR(mean, 0.0, 1e-4) << "map " << k;
    EXPECT_NEAR(var, 1.0, 1e-3) << "map " << k;
  }
  search.setNormalisation(sht::MapNormalisation::kMinMax);
  search.computeFeatures(frame, params);
  for (int k = 0; k < 19; ++k) {
    EXPECT_NEAR(search.features().col(k).minCoeff(), 0.0f, 1e-6) << "map " << k;
    EXPECT_NEAR(search.features().col(k).maxCoeff(), 1.0f, 1e-6) << "map " << k;
  }
  // 16-bit and 4-channel frames are accepted; bad ones are rejected with an exception.
  cv::Mat frame16;
  frame.convertTo(frame16, CV_16U, 257.0);
  EXPECT_NO_THROW(search.computeFeatures(frame16, params));
  cv::Mat bgra;
  cv::cvtColor(frame, bgra, cv::COLOR_BGR2BGRA);
  EXPECT_NO_THROW(search.computeFeatures(bgra, params));
  EXPECT_THROW(search.computeFeatures(cv::Mat(), params), std::invalid_argument);
  EXPECT_THROW(search.computeFeatures(cv::Mat(10, 10, CV_32FC3), params), std::invalid_argument);
}

TEST(SaliencySearch, FeaturesWithAPoolEqualTheSerialCallBitForBit) {
  // The 19 maps of colour, grey and BGRA frames at two map sizes, computed with 1-3 threads,
  // equal the serial call's bit for bit (Eigen ==).
  sht::detail::WorkPool pools[] = {sht::detail::WorkPool(1), sht::detail::WorkPool(2),
                                   sht::detail::WorkPool(3)};
  cv::RNG rng(13);
  cv::Mat colour(180, 320, CV_8UC3), grey, bgra;
  rng.fill(colour, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(colour, colour, cv::Size(5, 5), 1.5);
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(colour, bgra, cv::COLOR_BGR2BGRA);
  for (int side : {200, 72}) {
    sht::Params params;
    params.saliency_size = side;
    for (const cv::Mat* frame : {&colour, &grey, &bgra}) {
      sht::SaliencySearch serial;
      serial.computeFeatures(*frame, params);
      for (auto& pool : pools) {
        sht::SaliencySearch split;
        split.computeFeatures(*frame, params, &pool);
        split.computeFeatures(*frame, params, &pool);  // again, on the kept buffers
        ASSERT_TRUE(split.features() == serial.features())
            << "side " << side << " channels " << frame->channels() << " threads " << pool.size();
      }
    }
  }
}

TEST(SaliencySearch, SkinMapPeaksOnSkinChromaticity) {
  // The published mean chromaticity (r, g) = (0.4349, 0.3020) must give F_SK's maximum.
  sht::Params params;
  params.saliency_size = 32;
  cv::Mat frame(32, 64, CV_8UC3, cv::Scalar(200, 200, 200));  // grey: r = g = 1/3
  // Skin patch: R:G:B = 0.4349 : 0.3020 : 0.2631 at sum 600/255.
  frame(cv::Rect(32, 0, 32, 32)).setTo(cv::Scalar(0.2631 * 600, 0.3020 * 600, 0.4349 * 600));
  sht::SaliencySearch search;
  search.setNormalisation(sht::MapNormalisation::kMinMax);
  search.computeFeatures(frame, params);
  const Eigen::VectorXf sk = search.features().col(sht::SaliencySearch::kSkinMap);
  EXPECT_NEAR(sk(10 * 32 + 28), 1.0f, 1e-6);  // skin half (map x ≥ 16)
  EXPECT_NEAR(sk(10 * 32 + 3), 0.0f, 1e-6);   // grey half
}
