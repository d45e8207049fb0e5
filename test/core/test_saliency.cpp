// Tests of the steerable pyramid and the saliency-guided global search (paper §III).
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sht_tracker/saliency.hpp"
#include "sht_tracker/steerable_pyramid.hpp"
#include "sht_tracker/warp.hpp"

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
      image.at<float>(y, x) = static_cast<float>(
          std::cos(2.0 * kPi * (static_cast<double>(u) * x / size.width +
                                static_cast<double>(v) * y / size.height)));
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

TEST(SteerablePyramid, ReconstructionNeedsEveryBand) {
  // Dropping the high-pass residual of white noise must lose a sizeable share of it: guards
  // against a synthesis that ignores its input bands.
  sht::SteerablePyramid pyramid;
  pyramid.build(cv::Size(64, 64), 3, 4);
  const cv::Mat image = randomImage(cv::Size(64, 64), 5);
  std::vector<cv::Mat> bands;
  pyramid.decompose(image, &bands);
  bands[0].setTo(0);
  const double err = cv::norm(pyramid.reconstruct(bands), image, cv::NORM_L2) /
                     cv::norm(image, cv::NORM_L2);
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

TEST(SteerablePyramid, RejectsBadArguments) {
  sht::SteerablePyramid pyramid;
  EXPECT_THROW(pyramid.build(cv::Size(8, 200), 3, 4), std::invalid_argument);
  EXPECT_THROW(pyramid.build(cv::Size(200, 200), 0, 4), std::invalid_argument);
  EXPECT_THROW(pyramid.build(cv::Size(200, 200), 3, 0), std::invalid_argument);
  std::vector<cv::Mat> bands;
  EXPECT_THROW(pyramid.decompose(cv::Mat::zeros(200, 200, CV_32F), &bands),
               std::invalid_argument);
  pyramid.build(cv::Size(64, 64), 3, 4);
  EXPECT_THROW(pyramid.decompose(cv::Mat::zeros(63, 64, CV_32F), &bands), std::invalid_argument);
  EXPECT_THROW(pyramid.decompose(cv::Mat::zeros(64, 64, CV_8U), &bands), std::invalid_argument);
}
