// The integration mechanism of paper §IV (src/core/global_search.cpp): each of its three cases is
// reached by what the frame shows, with the default parameters, on synthetic frames:
//   (i)   θ* > τ̄c, candidate accepted: the target jumps far beyond the local search unchanged;
//   (ii)  τc < θ* < τ̄c, local search at the candidate: it jumps again, with its look changed;
//   (iii) θ* < τc, local search at the last estimate: the target is gone.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sht_tracker/tracker.hpp"

namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr int kSide = 48;  // target side, pixels

// Background: a smooth vertical grey ramp with a little fixed noise (seeded, so every run and
// every frame sees the same background).
cv::Mat background() {
  cv::Mat img(kHeight, kWidth, CV_8UC3);
  cv::Mat noise(kHeight, kWidth, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::NORMAL, 0, 3);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const int v = 100 + y / 8 + static_cast<int>(noise.at<uchar>(y, x)) % 7;
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(v), static_cast<uchar>(v),
                                          static_cast<uchar>(v));
    }
  }
  return img;
}

// A reddish square with a smooth texture (cosines of period 24 px), centred at `c`. `look`
// 1 is the first frame's appearance; lower values flatten the texture and shift its colour.
void drawTarget(cv::Mat* img, cv::Point c, double look) {
  for (int y = -kSide / 2; y < kSide / 2; ++y) {
    for (int x = -kSide / 2; x < kSide / 2; ++x) {
      const double t = std::cos(2 * M_PI * x / 24.0) * std::cos(2 * M_PI * y / 24.0);
      const double g = 70.0 * look * t;
      const cv::Vec3d base = cv::Vec3d(40, 70, 200) * look + cv::Vec3d(90, 110, 150) * (1 - look);
      cv::Vec3b& px = img->at<cv::Vec3b>(c.y + y, c.x + x);
      for (int k = 0; k < 3; ++k) px[k] = cv::saturate_cast<uchar>(base[k] + g);
    }
  }
}

cv::Rect2d boxAt(cv::Point c) {
  return cv::Rect2d(c.x - kSide / 2, c.y - kSide / 2, kSide, kSide);
}

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double i = (a & b).area();
  return i / (a.area() + b.area() - i);
}

TEST(Integration, EachOfTheThreeCasesIsReachedByWhatTheFrameShows) {
  const sht::Params params;  // the defaults: τc 0.165, τ̄c 0.8
  sht::Tracker tracker(params);
  const cv::Mat bg = background();
  const cv::Point start(80, 110), first_jump(240, 140), second_jump(120, 160);

  cv::Mat frame = bg.clone();
  drawTarget(&frame, start, 1.0);
  ASSERT_TRUE(tracker.init(frame, boxAt(start)).ok);
  for (int f = 0; f < 4; ++f) {  // a few frames in place: the models learn the target
    const sht::TrackResult r = tracker.update(frame);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_GT(iou(r.box, boxAt(start)), 0.8) << "frame " << f;
  }

  // (i) 165 px away (about 20 σ of the particles' spread), the same look.
  frame = bg.clone();
  drawTarget(&frame, first_jump, 1.0);
  sht::TrackResult r = tracker.update(frame);
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("jump, same look: theta* %.3f, case %s, IoU %.3f\n", r.best_candidate_confidence,
              sht::toString(r.search_case), iou(r.box, boxAt(first_jump)));
  EXPECT_EQ(r.search_case, sht::SearchCase::kAcceptCandidate);
  EXPECT_GT(r.best_candidate_confidence, params.tau_high);
  EXPECT_GT(iou(r.box, boxAt(first_jump)), 0.6);

  // (ii) 130 px away, texture and colour half-way to grey.
  frame = bg.clone();
  drawTarget(&frame, second_jump, 0.6);
  r = tracker.update(frame);
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("jump, changed look: theta* %.3f, case %s, IoU %.3f\n", r.best_candidate_confidence,
              sht::toString(r.search_case), iou(r.box, boxAt(second_jump)));
  EXPECT_EQ(r.search_case, sht::SearchCase::kLocalAtCandidate);
  EXPECT_GT(r.best_candidate_confidence, params.tau_low);
  EXPECT_LT(r.best_candidate_confidence, params.tau_high);
  EXPECT_GT(iou(r.box, boxAt(second_jump)), 0.5);

  // (iii) gone: the view is cut to a scene of random 8-px grey blocks, where nothing looks like
  // the target (on the plain background θ* stays near 0.34: the smooth ramp reconstructs well).
  cv::Mat blocks(kHeight / 8, kWidth / 8, CV_8UC1), busy;
  cv::RNG rng(11);
  rng.fill(blocks, cv::RNG::UNIFORM, 0, 256);
  cv::resize(blocks, blocks, cv::Size(kWidth, kHeight), 0, 0, cv::INTER_NEAREST);
  cv::cvtColor(blocks, busy, cv::COLOR_GRAY2BGR);
  r = tracker.update(busy);
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("gone: theta* %.3f, case %s, status %s\n", r.best_candidate_confidence,
              sht::toString(r.search_case), sht::toString(r.status));
  EXPECT_EQ(r.search_case, sht::SearchCase::kLocalAtLast);
  EXPECT_LE(r.best_candidate_confidence, params.tau_low);
  EXPECT_NE(r.status, sht::TrackStatus::kTracking);
}

}  // namespace
