// Every input the core rejects (Tracker::init / update / setParams, Params::set / validate)
// must come back with a message naming the value and the limit (docs/RELIABILITY.md lists the
// messages). One test per rejection path; each checks that the call is refused, that the
// tracker's state is kept, and the parts of the message a user needs to fix the input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <string>

#include "sht_tracker/params.hpp"
#include "sht_tracker/tracker.hpp"

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

cv::Mat frame(int w, int h, int type = CV_8UC3) {
  cv::Mat m(h, w, type);
  cv::RNG rng(7);
  rng.fill(m, cv::RNG::UNIFORM, 0, 255);
  return m;
}

sht::Params cheap() {
  sht::Params p;
  p.num_particles = 40;
  p.num_superpixel_candidates = 6;
  return p;
}

#define EXPECT_HAS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "message: " << (text)

// Initialised on a 64x48 frame; update() then refuses the frames below.
class Rejections : public ::testing::Test {
 protected:
  void SetUp() override {
    const sht::TrackResult r = tracker.init(frame(64, 48), cv::Rect2d(20, 10, 16, 16));
    ASSERT_TRUE(r.ok) << r.error;
  }
  // Refused by update; the tracker keeps tracking.
  std::string refusedFrame(const cv::Mat& image) {
    const sht::TrackResult r = tracker.update(image);
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(tracker.tracking());
    return r.error;
  }
  // Refused by init on a good frame; the tracker keeps its state.
  std::string refusedBox(const cv::Rect2d& box) {
    const double cx = tracker.state().cx;
    const sht::TrackResult r = tracker.init(frame(64, 48), box);
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(tracker.tracking());
    EXPECT_EQ(tracker.state().cx, cx);
    return r.error;
  }
  sht::Tracker tracker{cheap()};
};

TEST_F(Rejections, EmptyImage) {
  const std::string e = refusedFrame(cv::Mat());
  EXPECT_HAS(e, "empty");
}

TEST_F(Rejections, TooSmallImageNamesSizeAndRange) {
  const std::string e = refusedFrame(frame(7, 7));
  EXPECT_HAS(e, "7x7");
  EXPECT_HAS(e, "8x8 .. 16384x16384");
}

TEST_F(Rejections, TooWideImageNamesSizeAndRange) {
  const std::string e = refusedFrame(frame(16385, 8, CV_8UC1));
  EXPECT_HAS(e, "16385x8");
  EXPECT_HAS(e, "16384x16384");
}

TEST_F(Rejections, DepthNamesTheAcceptedDepths) {
  const std::string e = refusedFrame(frame(64, 48, CV_32FC3));
  EXPECT_HAS(e, "depth");
  EXPECT_HAS(e, "8-bit or 16-bit");
}

// The depth by name (32F) rather than OpenCV's enum value (5).
TEST_F(Rejections, DepthNamedByName) {
  EXPECT_HAS(refusedFrame(frame(64, 48, CV_32FC3)), "32F");
}

TEST_F(Rejections, ChannelsNameCountAndAccepted) {
  const std::string e = refusedFrame(frame(64, 48, CV_8UC2));
  EXPECT_HAS(e, "2 channels");
  EXPECT_HAS(e, "1, 3 or 4");
}

// A 3-D matrix (rows = cols = -1) is named as such, not as "empty image".
TEST_F(Rejections, ThreeDimensionalMatNamesDimensions) {
  const int sizes[] = {4, 64, 48};
  const cv::Mat cube(3, sizes, CV_8UC1, cv::Scalar(0));
  const std::string e = refusedFrame(cube);
  EXPECT_HAS(e, "3 dimensions");
  EXPECT_HAS(e, "expected 2");
}

TEST_F(Rejections, SizeChangeNamesBothSizesAndStops) {
  const sht::TrackResult r = tracker.update(frame(80, 48));
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(tracker.tracking());
  EXPECT_HAS(r.error, "64x48");
  EXPECT_HAS(r.error, "80x48");
}

TEST(RejectionsBeforeInit, UpdateBeforeInit) {
  sht::Tracker t(cheap());
  const sht::TrackResult r = t.update(frame(64, 48));
  EXPECT_FALSE(r.ok);
  EXPECT_HAS(r.error, "init");
}

TEST_F(Rejections, SmallBoxNamesSizeAndMinimum) {
  const std::string e = refusedBox(cv::Rect2d(10, 10, 1.5, 10));
  EXPECT_HAS(e, "1.5x10");
  EXPECT_HAS(e, "2x2");
}

TEST_F(Rejections, BoxOutsideNamesBoxAndImage) {
  const std::string e = refusedBox(cv::Rect2d(100, 10, 10, 10));
  EXPECT_HAS(e, "(100, 10, 10, 10)");
  EXPECT_HAS(e, "half inside");
  EXPECT_HAS(e, "64x48");
}

// A box more than twice the image in a side is never half inside, so this check answers first.
TEST_F(Rejections, HugeBoxNamesBoxAndImage) {
  const std::string e = refusedBox(cv::Rect2d(-300, -10, 600, 20));
  EXPECT_HAS(e, "(-300, -10, 600, 20)");
  EXPECT_HAS(e, "64x48");
}

TEST_F(Rejections, ThinStateNamesSizeAndLimits) {
  sht::AffineState s = tracker.state();
  s.scale = 1.0;  // 32 px wide (template_size 32)
  s.aspect = 0.01;
  const sht::TrackResult r = tracker.init(frame(64, 48), s);
  EXPECT_FALSE(r.ok);
  EXPECT_HAS(r.error, "32x0.32");
  EXPECT_HAS(r.error, "2x2 .. 4x the image size");
}

TEST_F(Rejections, NonFiniteBoxIsRefused) {
  EXPECT_HAS(refusedBox(cv::Rect2d(kNan, 10, 10, 10)), "non-finite");
}

// The box itself is in the message, as for the other box checks.
TEST_F(Rejections, NonFiniteBoxNamesTheBox) {
  EXPECT_HAS(refusedBox(cv::Rect2d(kNan, 10, 10, 10)), "(nan, 10, 10, 10)");
}

TEST_F(Rejections, NonPositiveStateIsRefused) {
  sht::AffineState s = tracker.state();
  s.scale = -1.0;
  const sht::TrackResult r = tracker.init(frame(64, 48), s);
  EXPECT_FALSE(r.ok);
  EXPECT_HAS(r.error, "non-positive");
}

// The offending field and its value ("scale = -1 must be > 0").
TEST_F(Rejections, NonPositiveStateNamesTheField) {
  sht::AffineState s = tracker.state();
  s.scale = -1.0;
  EXPECT_HAS(tracker.init(frame(64, 48), s).error, "scale = -1");
}

TEST(RejectionsParams, OutOfRangeNamesValueAndRange) {
  sht::Tracker t(cheap());
  sht::Params p = cheap();
  p.num_particles = 5001;
  std::string e;
  EXPECT_FALSE(t.setParams(p, &e));
  EXPECT_HAS(e, "num_particles = 5001");
  EXPECT_HAS(e, "[10, 5000]");
  EXPECT_EQ(t.pendingParams().num_particles, 40);
}

TEST(RejectionsParams, EveryRangeMessageNamesValueAndRange) {
  // For every parameter: just past its upper limit, and NaN for the real-valued ones.
  for (const sht::ParamInfo& info : sht::paramTable()) {
    if (info.type == sht::ParamType::kBool) continue;
    const double over = info.max_value + (info.type == sht::ParamType::kInt ? 1.0 : 0.5);
    if (over > 2147483647.0 && info.type == sht::ParamType::kInt) continue;
    sht::Params p;
    info.write(p, over);
    const std::vector<std::string> errors = p.validate();
    ASSERT_FALSE(errors.empty()) << info.name;
    EXPECT_HAS(errors.front(), info.name + " = ");
    EXPECT_HAS(errors.front(), "allowed range [");
    if (info.type == sht::ParamType::kDouble) {
      sht::Params q;
      info.write(q, kNan);
      ASSERT_FALSE(q.validate().empty()) << info.name;
      EXPECT_HAS(q.validate().front(), info.name + " = nan");
    }
  }
}

TEST(RejectionsParams, OddTemplateSize) {
  sht::Params p;
  p.template_size = 33;
  ASSERT_FALSE(p.valid());
  EXPECT_HAS(p.validate().front(), "template_size = 33 must be even");
}

TEST(RejectionsParams, ThresholdOrders) {
  sht::Params p;
  p.tau_low = 0.3;
  p.tau_high = 0.6;  // set here so the message does not depend on the defaults
  p.tau_weight = 0.9;
  p.lost_threshold = 0.5;
  p.occlusion_ratio_add = 0.7;
  const std::vector<std::string> errors = p.validate();
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_HAS(errors[0], "tau_low < tau_weight < tau_high is required, got 0.3, 0.9, 0.6");
  EXPECT_HAS(errors[1], "lost_threshold = 0.5 must not exceed low_confidence_threshold = 0.35");
  EXPECT_HAS(errors[2], "occlusion_ratio_add = 0.7 must not exceed occlusion_ratio_skip = 0.6");
}

TEST(RejectionsParams, SetTextErrors) {
  sht::Params p;
  std::string e;
  EXPECT_FALSE(p.set("num_particles", "abc", &e));
  EXPECT_HAS(e, "num_particles: 'abc' is not a number");
  EXPECT_FALSE(p.set("num_particles", "1.5", &e));
  EXPECT_HAS(e, "'1.5' is not a whole number");
  EXPECT_FALSE(p.set("use_refinement", "2", &e));
  EXPECT_HAS(e, "'2' is not a boolean");
  EXPECT_FALSE(p.set("no_such", "1", &e));
  EXPECT_HAS(e, "unknown parameter 'no_such'");
}

// An integer given as 1e999 (or 1e10) is refused by set(), naming what was given and the range,
// and the stored value is kept (it used to be clamped to ±2147483647 and reported as that).
TEST(RejectionsParams, HugeIntegerNamesTheGivenText) {
  sht::Params p;
  std::string e;
  EXPECT_FALSE(p.set("num_particles", "1e999", &e));
  EXPECT_HAS(e, "1e999");
  EXPECT_HAS(e, "[10, 5000]");
  EXPECT_EQ(p.num_particles, 600);
  EXPECT_FALSE(p.set("seed", "1e10", &e));
  EXPECT_HAS(e, "1e10");
  EXPECT_EQ(p.seed, 1);
  EXPECT_FALSE(p.set("num_particles", "nan", &e));
  EXPECT_HAS(e, "nan");
}

}  // namespace
