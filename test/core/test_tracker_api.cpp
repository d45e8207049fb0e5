// The Tracker's diagnostic confidenceAt() and its handling of the caller's frames: the
// diagnostic changes nothing in the track, scores what the model knows highest, and refuses
// what it cannot score; frames of either encoding are never written into. The models' life
// cycle: a model switched off is forgotten, switched on again it is trained afresh from the last
// estimate; the const readers do not run the pending learning.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <vector>

#include "sht_tracker/geometry.hpp"
#include "sht_tracker/params.hpp"
#include "sht_tracker/superpixel_matching.hpp"
#include "sht_tracker/tracker.hpp"

namespace {

constexpr int kWidth = 160, kHeight = 120;
const cv::Rect2d kBox(60, 40, 32, 32);

// Smooth random texture (blurred noise stretched to the full 0-255 range), the same for a seed.
cv::Mat texture(int seed, int type = CV_8UC3) {
  cv::Mat m(kHeight, kWidth, CV_8UC3);
  cv::RNG rng(static_cast<uint64_t>(seed));
  rng.fill(m, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(m, m, cv::Size(0, 0), 2.0);
  cv::normalize(m, m, 0, 255, cv::NORM_MINMAX);
  if (type == CV_8UC1) cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
  return m;
}

// A faint texture with a full-contrast one inside kBox: one target, no look-alike.
cv::Mat scene(int seed) {
  cv::Mat m = texture(seed);
  m.convertTo(m, CV_8UC3, 0.25, 96);
  texture(seed + 100)(cv::Rect(kBox)).copyTo(m(cv::Rect(kBox)));
  return m;
}

// The frame shifted right by dx pixels: the target moves with it.
cv::Mat shifted(const cv::Mat& m, int dx) {
  cv::Mat out;
  const cv::Mat warp = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, 0);
  cv::warpAffine(m, out, warp, m.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

sht::Params cheap() {
  sht::Params p;
  p.num_particles = 120;
  p.num_superpixel_candidates = 20;
  return p;
}

bool sameState(const sht::AffineState& a, const sht::AffineState& b) {
  return a.cx == b.cx && a.cy == b.cy && a.rotation == b.rotation && a.scale == b.scale &&
         a.aspect == b.aspect && a.skew == b.skew;
}

TEST(ConfidenceAt, TheInitBoxScoresOneAndAShiftedBoxLess) {
  const cv::Mat f0 = texture(3);
  sht::Tracker tracker(cheap());
  ASSERT_TRUE(tracker.init(f0, kBox).ok);
  std::string error;
  // At init the model is the init patch alone (its mean, no basis yet): zero error.
  const double at_box = tracker.confidenceAt(f0, kBox, &error);
  EXPECT_NEAR(at_box, 1.0, 1e-6) << error;
  const double off = tracker.confidenceAt(f0, cv::Rect2d(kBox.x + 16, kBox.y, 32, 32), &error);
  EXPECT_TRUE(std::isfinite(off)) << error;
  EXPECT_LT(off, at_box - 0.05);
  // The affine-state overload gives the same value for the same box.
  const sht::AffineState s = sht::boxToState(kBox, tracker.params().template_size);
  EXPECT_DOUBLE_EQ(tracker.confidenceAt(f0, s), at_box);
}

TEST(ConfidenceAt, CallingItChangesNothingInTheTrack) {
  sht::Tracker plain(cheap()), probed(cheap());
  const cv::Mat f0 = scene(5);
  ASSERT_TRUE(plain.init(f0, kBox).ok);
  ASSERT_TRUE(probed.init(f0, kBox).ok);
  for (int t = 1; t <= 12; ++t) {
    const cv::Mat f = shifted(f0, 2 * t);
    // Probed before every update, at the box that would be right and at one that would not.
    EXPECT_TRUE(std::isfinite(probed.confidenceAt(f, cv::Rect2d(kBox.x + 2 * t, kBox.y, 32, 32))));
    EXPECT_TRUE(std::isfinite(probed.confidenceAt(f, cv::Rect2d(10, 10, 20, 30))));
    const sht::TrackResult a = plain.update(f);
    const sht::TrackResult b = probed.update(f);
    ASSERT_TRUE(a.ok && b.ok) << a.error << b.error;
    EXPECT_TRUE(sameState(plain.state(), probed.state())) << "frame " << t;
    EXPECT_EQ(a.confidence, b.confidence) << "frame " << t;
  }
  // And the track followed the texture (so the comparison is of a working tracker).
  EXPECT_NEAR(plain.state().cx, kBox.x + 16 + 24, 3.0);
}

TEST(ConfidenceAt, RefusesWhatItCannotScore) {
  std::string error;
  sht::Tracker idle(cheap());
  EXPECT_TRUE(std::isnan(idle.confidenceAt(texture(1), kBox, &error)));
  EXPECT_NE(error.find("not tracking"), std::string::npos) << error;

  sht::Tracker tracker(cheap());
  ASSERT_TRUE(tracker.init(texture(1), kBox).ok);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(tracker.confidenceAt(texture(1), cv::Rect2d(nan, 0, 10, 10), &error)));
  EXPECT_NE(error.find("non-finite"), std::string::npos) << error;
  EXPECT_TRUE(std::isnan(tracker.confidenceAt(texture(1), cv::Rect2d(0, 0, 0, 10), &error)));
  sht::AffineState bad = tracker.state();
  bad.scale = -1.0;
  EXPECT_TRUE(std::isnan(tracker.confidenceAt(texture(1), bad, &error)));
  EXPECT_NE(error.find("not valid"), std::string::npos) << error;
  EXPECT_TRUE(std::isnan(tracker.confidenceAt(cv::Mat(), kBox, &error)));
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
  EXPECT_TRUE(std::isnan(tracker.confidenceAt(cv::Mat(kHeight, kWidth, CV_32FC3), kBox, &error)));
  EXPECT_NE(error.find("depth"), std::string::npos) << error;
  EXPECT_TRUE(std::isnan(tracker.confidenceAt(cv::Mat(60, 80, CV_8UC3, cv::Scalar::all(9)), kBox,
                                              &error)));
  EXPECT_NE(error.find("80x60"), std::string::npos) << error;
  // None of it stopped the tracker.
  EXPECT_TRUE(tracker.tracking());
  EXPECT_TRUE(tracker.update(texture(1)).ok);
}

// The tracker keeps views of the caller's frames (no copy of a BGR or grey 8-bit frame). A frame
// of the other encoding must not be converted into the buffer of the caller's previous frame:
// with a camera that switches between mono8 and bgr8 at the same size, that wrote the grey
// frame over the caller's (or a ROS message's) earlier colour image.
TEST(CallerFrames, AreNeverWrittenIntoWhenTheEncodingChanges) {
  sht::Tracker tracker(cheap());
  const cv::Mat colour0 = texture(11), grey1 = texture(12, CV_8UC1), colour2 = texture(13);
  const cv::Mat grey3 = texture(14, CV_8UC1);
  const cv::Mat keep0 = colour0.clone(), keep1 = grey1.clone(), keep2 = colour2.clone();
  ASSERT_TRUE(tracker.init(colour0, kBox).ok);
  ASSERT_TRUE(tracker.update(grey1).ok);
  ASSERT_TRUE(tracker.update(colour2).ok);
  ASSERT_TRUE(tracker.update(grey3).ok);
  EXPECT_EQ(cv::norm(colour0, keep0, cv::NORM_INF), 0.0) << "colour frame written into";
  EXPECT_EQ(cv::norm(grey1, keep1, cv::NORM_INF), 0.0) << "grey frame written into";
  EXPECT_EQ(cv::norm(colour2, keep2, cv::NORM_INF), 0.0) << "colour frame written into";
  // A BGRA frame after a BGR one: converted into a buffer of the tracker's own as well.
  const cv::Mat colour4 = texture(15), keep4 = colour4.clone();
  cv::Mat bgra;
  cv::cvtColor(texture(16), bgra, cv::COLOR_BGR2BGRA);
  ASSERT_TRUE(tracker.update(colour4).ok);
  ASSERT_TRUE(tracker.update(bgra).ok);
  EXPECT_EQ(cv::norm(colour4, keep4, cv::NORM_INF), 0.0) << "colour frame written into";
}

}  // namespace

// warmUp() does its work once, for the first of two threads that call it together, and leaves
// no trace in a tracker run after it (this binary calls it nowhere else).
TEST(WarmUp, RunsOnceAndChangesNoLaterTrack) {
  auto run = [] {
    sht::Tracker t(cheap());
    std::vector<sht::AffineState> states{t.init(scene(3), kBox).state};
    for (int k = 1; k <= 4; ++k) states.push_back(t.update(shifted(scene(3), 2 * k)).state);
    return states;
  };
  const std::vector<sht::AffineState> before = run();
  bool first = false, second = false;
  std::thread a([&first] { first = sht::warmUp(); });
  std::thread b([&second] { second = sht::warmUp(); });
  a.join();
  b.join();
  EXPECT_NE(first, second) << "exactly one of two concurrent calls does the work";
  EXPECT_FALSE(sht::warmUp());
  const std::vector<sht::AffineState> after = run();
  ASSERT_EQ(after.size(), before.size());
  for (size_t k = 0; k < before.size(); ++k) {
    EXPECT_TRUE(sameState(before[k], after[k])) << "frame " << k + 1;
  }
}

// The HSV template, switched off while tracking, is forgotten; switched on again, the next
// answer trains it from the last estimate on that frame, as init trains it from the init box;
// and histogramTemplate(), a const reader, shows it before the pending learning runs.
TEST(ModelLifeCycle, ASwitchedOffModelStartsAfreshFromTheLastEstimate) {
  sht::Params p = cheap();
  p.motion_velocity_share = 0.0;  // the frame's search then starts at state() itself
  sht::Tracker tracker(p);
  ASSERT_TRUE(tracker.init(scene(1), kBox).ok);
  const std::vector<float> at_init = tracker.histogramTemplate();
  ASSERT_EQ(at_init.size(), static_cast<size_t>(sht::kHistogramLength));
  for (int k = 1; k <= 3; ++k) ASSERT_TRUE(tracker.update(shifted(scene(1), k)).ok);
  EXPECT_NE(tracker.histogramTemplate(), at_init) << "the template did not learn";

  p.use_superpixel_matching = false;
  ASSERT_TRUE(tracker.setParams(p));
  ASSERT_TRUE(tracker.update(shifted(scene(1), 4)).ok);
  EXPECT_TRUE(tracker.histogramTemplate().empty()) << "switched off, the template is kept";

  p.use_superpixel_matching = true;
  ASSERT_TRUE(tracker.setParams(p));
  const sht::AffineState last = tracker.state();
  const cv::Mat frame = shifted(scene(1), 5);
  ASSERT_TRUE(tracker.answer(frame).ok);
  ASSERT_TRUE(tracker.learningPending());
  sht::SuperpixelMatcher fresh;
  fresh.init(frame, last, tracker.params());
  const Eigen::VectorXf& h = fresh.histogramTemplate();
  EXPECT_EQ(tracker.histogramTemplate(), std::vector<float>(h.data(), h.data() + h.size()));
  EXPECT_TRUE(tracker.learningPending()) << "a const reader ran the learning";
  tracker.learn();
  EXPECT_NE(tracker.histogramTemplate(), std::vector<float>(h.data(), h.data() + h.size()));
}
