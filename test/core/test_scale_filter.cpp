// The scale filter (scale_filter.hpp): it must find how much a textured target grew or shrank,
// stay at 1 on an unchanged frame, refuse unusable input, and the tracker must run it, time it
// and switch it off and on cleanly.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sht_tracker/params.hpp"
#include "sht_tracker/scale_filter.hpp"
#include "sht_tracker/tracker.hpp"
#include "core/work_pool.hpp"

namespace {

// A 240×240 frame with a smooth random texture (seeded) inside a 60×60 square at the centre
// and a flat grey background.
cv::Mat texturedFrame() {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> grey(0, 255);
  cv::Mat noise(30, 30, CV_8UC1);
  for (int y = 0; y < noise.rows; ++y) {
    for (int x = 0; x < noise.cols; ++x) noise.at<uchar>(y, x) = static_cast<uchar>(grey(rng));
  }
  cv::Mat target;
  cv::resize(noise, target, cv::Size(60, 60), 0, 0, cv::INTER_CUBIC);
  cv::Mat frame(240, 240, CV_8UC1, cv::Scalar(128));
  target.copyTo(frame(cv::Rect(90, 90, 60, 60)));
  return frame;
}

// The frame scaled by `factor` about its centre (the target grows or shrinks in place).
cv::Mat scaledAboutCentre(const cv::Mat& frame, double factor) {
  const cv::Point2f c(119.5f, 119.5f);
  const cv::Mat m = cv::getRotationMatrix2D(c, 0.0, factor);
  cv::Mat out;
  cv::warpAffine(frame, out, m, frame.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

// The frame stretched about its centre: heights × √factor, widths / √factor (the target's
// height/width ratio × factor at the same area).
cv::Mat stretchedAboutCentre(const cv::Mat& frame, double factor) {
  const double sx = 1.0 / std::sqrt(factor), sy = std::sqrt(factor);
  const double c = 119.5;
  const cv::Matx23d m(sx, 0.0, c - sx * c, 0.0, sy, c - sy * c);
  cv::Mat out;
  cv::warpAffine(frame, out, cv::Mat(m), frame.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

const cv::Point2d kCentre(119.5, 119.5);
const cv::Size2d kSize(60, 60);

}  // namespace

TEST(ScaleFilter, FindsHowMuchTheTargetGrewOrShrank) {
  const sht::Params p;
  const cv::Mat frame = texturedFrame();
  for (double factor : {0.86, 0.92, 1.08, 1.16}) {
    sht::ScaleFilter f;
    f.init(frame, kCentre, kSize, p);
    ASSERT_TRUE(f.initialised());
    const double found = f.detect(scaledAboutCentre(frame, factor), kCentre, kSize, p);
    // Within one step of the truth (the filter answers in steps of scale_filter_step).
    EXPECT_LE(std::fabs(std::log(found / factor)), std::log(p.scale_filter_step) * 1.01)
        << "scaled by " << factor << ", found " << found;
    EXPECT_EQ(static_cast<int>(f.lastResponse().size()), p.scale_filter_scales);
  }
}

// scale_filter_interpolate: between two samples the parabola's peak is nearer the truth than the
// best sample, and never further than half a step from it.
TEST(ScaleFilter, InterpolatedPeakFallsBetweenTheSamples) {
  sht::Params discrete;
  sht::Params interpolated;
  interpolated.scale_filter_interpolate = true;
  const cv::Mat frame = texturedFrame();
  const double step = std::log(discrete.scale_filter_step);
  double error_discrete = 0.0, error_interpolated = 0.0;
  for (double factor : {0.95, 0.97, 0.99, 1.01, 1.03, 1.05}) {
    const cv::Mat scaled = scaledAboutCentre(frame, factor);
    sht::ScaleFilter a, b;
    a.init(frame, kCentre, kSize, discrete);
    b.init(frame, kCentre, kSize, interpolated);
    const double d = std::fabs(std::log(a.detect(scaled, kCentre, kSize, discrete) / factor));
    const double i =
        std::fabs(std::log(b.detect(scaled, kCentre, kSize, interpolated) / factor));
    EXPECT_LE(i, 0.6 * step) << "scaled by " << factor;
    error_discrete += d;
    error_interpolated += i;
  }
  EXPECT_LT(error_interpolated, 0.7 * error_discrete);
}

TEST(ScaleFilter, AspectAxisFindsHowMuchTheShapeChanged) {
  const sht::Params p;
  const cv::Mat frame = texturedFrame();
  for (double factor : {0.86, 0.92, 1.08, 1.16}) {
    sht::ScaleFilter f(sht::ScaleFilter::Axis::kAspect);
    EXPECT_EQ(f.axis(), sht::ScaleFilter::Axis::kAspect);
    f.init(frame, kCentre, kSize, p);
    ASSERT_TRUE(f.initialised());
    const double found = f.detect(stretchedAboutCentre(frame, factor), kCentre, kSize, p);
    EXPECT_LE(std::fabs(std::log(found / factor)), std::log(p.scale_filter_step) * 1.01)
        << "aspect × " << factor << ", found " << found;
    // A pure change of size is no change of shape: the aspect filter stays near 1 (one step),
    // where the scale filter sees it.
    const double grown = f.detect(scaledAboutCentre(frame, 1.12), kCentre, kSize, p);
    EXPECT_LE(std::fabs(std::log(grown)), std::log(p.scale_filter_step) * 1.01)
        << "scaled by 1.12, aspect filter found " << grown;
  }
  EXPECT_DOUBLE_EQ(sht::ScaleFilter().detect(frame, kCentre, kSize, p), 1.0);
}

TEST(ScaleFilter, UnchangedFrameGivesOneAndBadInputGivesOne) {
  const sht::Params p;
  const cv::Mat frame = texturedFrame();
  sht::ScaleFilter f;
  EXPECT_DOUBLE_EQ(f.detect(frame, kCentre, kSize, p), 1.0);  // not initialised
  f.init(frame, kCentre, kSize, p);
  EXPECT_DOUBLE_EQ(f.detect(frame, kCentre, kSize, p), 1.0);
  EXPECT_DOUBLE_EQ(f.detect(cv::Mat(), kCentre, kSize, p), 1.0);
  EXPECT_DOUBLE_EQ(f.detect(frame, cv::Point2d(NAN, 1.0), kSize, p), 1.0);
  EXPECT_DOUBLE_EQ(f.detect(frame, kCentre, cv::Size2d(0, 60), p), 1.0);
  cv::Mat colour;
  cv::cvtColor(frame, colour, cv::COLOR_GRAY2BGR);
  EXPECT_DOUBLE_EQ(f.detect(colour, kCentre, kSize, p), 1.0);  // wants CV_8UC1
  sht::ScaleFilter g;
  g.init(cv::Mat(), kCentre, kSize, p);
  EXPECT_FALSE(g.initialised());
  // A box far outside the frame (border replicated) still gives a finite step.
  const double outside = f.detect(frame, cv::Point2d(-500, -500), kSize, p);
  EXPECT_TRUE(std::isfinite(outside));
  EXPECT_GT(outside, 0.0);
}

TEST(ScaleFilter, UpdateKeepsTheAnswerOnTheTrainedFrame) {
  const sht::Params p;
  const cv::Mat frame = texturedFrame();
  sht::ScaleFilter f;
  f.init(frame, kCentre, kSize, p);
  const cv::Mat bigger = scaledAboutCentre(frame, 1.1);
  for (int i = 0; i < 20; ++i) f.update(frame, kCentre, kSize, p);
  EXPECT_DOUBLE_EQ(f.detect(frame, kCentre, kSize, p), 1.0);
  EXPECT_GT(f.detect(bigger, kCentre, kSize, p), 1.05);
}

TEST(ScaleFilter, UpdateAtTheRescaledBoxLearnsAsFromFreshSamples) {
  // detect() on a grown target, then update() at the box it rescaled: the update takes most of
  // its samples from detect()'s. A twin filter whose detect() looked at another box (nothing
  // to reuse) computes every sample again. Both must have learnt the same filter: their next
  // responses are equal bit for bit.
  sht::Params p;
  p.scale_filter_rate = 0.3;  // a large step, so that a wrong sample would show
  const cv::Mat frame = texturedFrame();
  const cv::Mat bigger = scaledAboutCentre(frame, 1.1);
  sht::ScaleFilter reused, fresh;
  reused.init(frame, kCentre, kSize, p);
  fresh.init(frame, kCentre, kSize, p);
  const double factor = reused.detect(bigger, kCentre, kSize, p);
  ASSERT_GT(factor, 1.05);
  const cv::Size2d grown(kSize.width * factor, kSize.height * factor);
  fresh.detect(bigger, cv::Point2d(kCentre.x + 3.0, kCentre.y), kSize, p);
  reused.update(bigger, kCentre, grown, p);
  fresh.update(bigger, kCentre, grown, p);
  const cv::Mat shrunk = scaledAboutCentre(frame, 0.95);
  EXPECT_EQ(reused.detect(shrunk, kCentre, grown, p), fresh.detect(shrunk, kCentre, grown, p));
  EXPECT_EQ(reused.lastResponse(), fresh.lastResponse());
}

TEST(ScaleFilter, DetectAndUpdateWithAPoolEqualTheSerialCallsBitForBit) {
  // With a pool the 33 (17, 5) samples' HOG and the DFT rows go in chunks to its threads: over
  // frames that grow, shrink and stretch, with update() both at detect()'s box (its spectrum)
  // and at the rescaled box (reused samples), every factor and response equals those of a
  // serial twin, for both axes and 1-3 threads.
  const cv::Mat frame = texturedFrame();
  const std::vector<cv::Mat> frames = {scaledAboutCentre(frame, 1.1), scaledAboutCentre(frame, 0.93),
                                       stretchedAboutCentre(frame, 1.15), frame};
  sht::detail::WorkPool pools[] = {sht::detail::WorkPool(1), sht::detail::WorkPool(2),
                                   sht::detail::WorkPool(3)};
  for (auto axis : {sht::ScaleFilter::Axis::kScale, sht::ScaleFilter::Axis::kAspect}) {
    for (int scales : {33, 17, 5}) {
      sht::Params p;
      p.scale_filter_scales = scales;
      p.scale_filter_rate = 0.3;
      for (auto& pool : pools) {
        sht::ScaleFilter serial(axis), split(axis);
        serial.init(frame, kCentre, kSize, p);
        split.init(frame, kCentre, kSize, p);
        cv::Size2d size = kSize;
        for (size_t i = 0; i < frames.size(); ++i) {
          const double a = serial.detect(frames[i], kCentre, size, p);
          const double b = split.detect(frames[i], kCentre, size, p, &pool);
          ASSERT_EQ(a, b) << "frame " << i << " scales " << scales << " threads " << pool.size();
          ASSERT_EQ(serial.lastResponse(), split.lastResponse()) << "frame " << i;
          // Odd frames: update at the box detect() sampled; even: at the rescaled box.
          const cv::Size2d next = i % 2 ? size : cv::Size2d(size.width * a, size.height * a);
          serial.update(frames[i], kCentre, next, p);
          split.update(frames[i], kCentre, next, p, &pool);
          size = next;
        }
        // A last detect() compares the filters both learnt.
        const double a = serial.detect(frame, cv::Point2d(121.0, 118.0), size, p);
        const double b = split.detect(frame, cv::Point2d(121.0, 118.0), size, p, &pool);
        EXPECT_EQ(a, b);
        EXPECT_EQ(serial.lastResponse(), split.lastResponse());
      }
    }
  }
}

TEST(ScaleFilter, ParametersAreValidated) {
  sht::Params p;
  EXPECT_TRUE(p.valid());
  p.scale_filter_cell = 3;
  EXPECT_FALSE(p.valid());
  p.scale_filter_cell = 8;
  p.scale_filter_scales = 32;
  EXPECT_FALSE(p.valid());
  p.scale_filter_scales = 17;
  EXPECT_TRUE(p.valid());
  // The scale spread of the particles follows the switch.
  EXPECT_DOUBLE_EQ(p.effectiveSigmaScale(), p.scale_filter_sigma_scale);
  p.use_scale_filter = false;
  EXPECT_DOUBLE_EQ(p.effectiveSigmaScale(), p.sigma_scale);
}

namespace {

// A tracker started with the filter `flag` on (the other one off), then switched off and on
// again mid-track: the stage time "scale" (both filters) must follow, the box stay finite.
void checkSwitchesOffAndOn(bool sht::Params::*flag) {
  cv::Mat frame;
  cv::cvtColor(texturedFrame(), frame, cv::COLOR_GRAY2BGR);
  sht::Params p;
  p.use_scale_filter = false;
  p.use_aspect_filter = false;
  p.*flag = true;
  sht::Tracker t(p);
  ASSERT_TRUE(t.init(frame, cv::Rect2d(90, 90, 60, 60)).ok);
  for (bool on : {true, false, true}) {
    p.*flag = on;
    ASSERT_TRUE(t.setParams(p));
    const sht::TrackResult r = t.update(frame);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.timings_ms.count("scale"), on ? 1u : 0u);
    EXPECT_TRUE(std::isfinite(r.box.width) && std::isfinite(r.box.height));
  }
}

}  // namespace

TEST(ScaleFilter, TrackerTimesItAndSwitchesItOffAndOn) {
  checkSwitchesOffAndOn(&sht::Params::use_scale_filter);
}

TEST(ScaleFilter, TrackerFollowsAStretchedTargetWithTheAspectFilter) {
  // The target's height/width ratio grows by 8 % a frame for three frames (about 1.26 in all),
  // its area unchanged; the particles explore the aspect only with σ_a 0.005. The scale filter
  // is off: its errors in size mislead the aspect filter (params.def, use_aspect_filter).
  cv::Mat frame;
  cv::cvtColor(texturedFrame(), frame, cv::COLOR_GRAY2BGR);
  const cv::Rect2d init(90, 90, 60, 60);
  double ratio[2] = {0.0, 0.0};
  for (int on = 0; on < 2; ++on) {
    sht::Params p;
    p.use_aspect_filter = on == 1;
    p.use_scale_filter = false;
    p.use_global_search = false;  // the flat background has nothing for it to find
    sht::Tracker t(p);
    ASSERT_TRUE(t.init(frame, init).ok);
    sht::TrackResult r;
    for (int k = 1; k <= 3; ++k) {
      r = t.update(stretchedAboutCentre(frame, std::pow(1.08, k)));
      ASSERT_TRUE(r.ok);
      EXPECT_EQ(r.timings_ms.count("scale"), on == 1 ? 1u : 0u);
    }
    ratio[on] = r.box.height / r.box.width;
  }
  const double truth = std::pow(1.08, 3);
  EXPECT_LT(std::fabs(std::log(ratio[1] / truth)), 0.06) << "with the filter: " << ratio[1];
  EXPECT_GT(std::fabs(std::log(ratio[0] / truth)), std::fabs(std::log(ratio[1] / truth)))
      << "without " << ratio[0] << ", with " << ratio[1];
  // Switched off and on again mid-track: it restarts from the last estimate, no crash.
  checkSwitchesOffAndOn(&sht::Params::use_aspect_filter);
}
