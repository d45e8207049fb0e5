// The nodelet's standard outputs and start-up init without a ROS master: ~track_box's
// convention (opencv_apps/RotatedRect as cv::RotatedRect), ~init_box decoding, the frame
// buffer's byte bound, the /diagnostics status task, the debug images' content, and the
// background task that runs the model updates.
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <limits>
#include <vector>

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "background_task.hpp"
#include "conversions.hpp"
#include "diagnostics.hpp"
#include "frame_buffer.hpp"
#include "overlay.hpp"
#include "sht_tracker/geometry.hpp"
#include "sht_tracker/superpixel_matching.hpp"

namespace {

using diagnostic_msgs::DiagnosticStatus;
using sht_tracker::DiagnosticSnapshot;
using sht_tracker::DiagnosticThresholds;

sht::TrackResult resultAt(const sht::AffineState& s, int template_size) {
  sht::TrackResult r;
  r.ok = true;
  r.status = sht::TrackStatus::kTracking;
  r.state = s;
  r.corners = sht::stateCorners(s, template_size);
  r.box = sht::stateBox(s, template_size);
  return r;
}

// ---- ~track_box ------------------------------------------------------------------------------

TEST(TrackBox, RotatedRectCornersAreTheTrackedCorners) {
  // cv::RotatedRect::points() of the message must give the tracked quadrilateral: that pins the
  // sign and unit of the angle (a radian or counter-clockwise angle puts the corners elsewhere).
  for (double degrees : {0.0, 20.0, -35.0, 90.0, 170.0, -179.0}) {
    sht::AffineState s;
    s.cx = 200.0;
    s.cy = 120.0;
    s.scale = 2.0;
    s.aspect = 1.5;
    s.rotation = degrees * CV_PI / 180.0;
    const sht::TrackResult r = resultAt(s, 32);
    const opencv_apps::RotatedRect m = sht_tracker::toRotatedRect(r);
    EXPECT_NEAR(m.angle, degrees, 1e-9);
    EXPECT_NEAR(m.size.width, 64.0, 1e-9);
    EXPECT_NEAR(m.size.height, 96.0, 1e-9);
    EXPECT_NEAR(m.center.x, 200.0, 1e-12);
    EXPECT_NEAR(m.center.y, 120.0, 1e-12);
    const cv::RotatedRect rect(cv::Point2f(float(m.center.x), float(m.center.y)),
                               cv::Size2f(float(m.size.width), float(m.size.height)),
                               float(m.angle));
    cv::Point2f pts[4];
    rect.points(pts);
    // points() gives BL, TL, TR, BR (for angle 0).
    const int order[4] = {1, 2, 3, 0};  // tracked TL, TR, BR, BL -> points() index
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(pts[order[k]].x, r.corners[size_t(k)].x, 1e-3) << degrees << " corner " << k;
      EXPECT_NEAR(pts[order[k]].y, r.corners[size_t(k)].y, 1e-3) << degrees << " corner " << k;
    }
  }
}

TEST(TrackBox, AngleIsWrappedToHalfOpenRange) {
  sht::AffineState s;
  s.rotation = 3.0 * CV_PI;  // 540 degrees
  EXPECT_NEAR(sht_tracker::toRotatedRect(resultAt(s, 32)).angle, 180.0, 1e-9);
  s.rotation = -CV_PI / 2.0 - 2.0 * CV_PI;
  EXPECT_NEAR(sht_tracker::toRotatedRect(resultAt(s, 32)).angle, -90.0, 1e-9);
}

// ---- ~init_box -------------------------------------------------------------------------------

TEST(InitBox, DecodesToTheBoxCorners) {
  geometry_msgs::Polygon p;
  std::string error;
  ASSERT_TRUE(sht_tracker::initBoxToPolygon({81, 217, 69, 73}, &p, &error)) << error;
  ASSERT_EQ(p.points.size(), 2u);
  EXPECT_FLOAT_EQ(p.points[0].x, 81.0f);
  EXPECT_FLOAT_EQ(p.points[0].y, 217.0f);
  EXPECT_FLOAT_EQ(p.points[1].x, 150.0f);
  EXPECT_FLOAT_EQ(p.points[1].y, 290.0f);
  // ~init takes it: the same box.
  sht_tracker::InitTarget t;
  ASSERT_TRUE(sht_tracker::polygonToInit(p, 32, &t, &error));
  EXPECT_EQ(t.box, cv::Rect2d(81, 217, 69, 73));
}

TEST(InitBox, BadBoxesSayWhy) {
  geometry_msgs::Polygon p;
  std::string error;
  EXPECT_FALSE(sht_tracker::initBoxToPolygon({1, 2, 3}, &p, &error));
  EXPECT_EQ(error, "~init_box has 3 values; expected [x, y, w, h]");
  EXPECT_FALSE(sht_tracker::initBoxToPolygon(
      {1, std::numeric_limits<double>::quiet_NaN(), 10, 10}, &p, &error));
  EXPECT_EQ(error, "~init_box has a non-finite value; expected [x, y, w, h]");
  // A negative width would otherwise flip into a valid box on the other side.
  EXPECT_FALSE(sht_tracker::initBoxToPolygon({100, 100, -40, 40}, &p, &error));
  EXPECT_EQ(error, "~init_box size -40x40 is smaller than the minimum 2x2");
  EXPECT_FALSE(sht_tracker::initBoxToPolygon({100, 100, 40, 1}, &p, &error));
  EXPECT_EQ(error, "~init_box size 40x1 is smaller than the minimum 2x2");
}

// ---- frame buffer byte bound -----------------------------------------------------------------

sht_tracker::BufferedFrame frameOf(size_t bytes, uint64_t index) {
  sht_tracker::BufferedFrame f;
  f.index = index;
  f.header.stamp = ros::Time(100.0 + double(index));
  auto msg = boost::make_shared<sensor_msgs::Image>();
  msg->data.assign(bytes, 0);
  f.image = msg;
  return f;
}

// Tasks run one at a time, in order, off the caller's thread; wait() returns once the last one
// has finished and reports what it threw, once.
TEST(BackgroundTask, RunsTasksInOrderOneAtATimeAndReportsWhatTheyThrow) {
  sht_tracker::BackgroundTask task;
  EXPECT_EQ(task.wait(), "");  // nothing started: returns at once
  std::vector<int> order;
  std::atomic<int> running{0}, most{0};
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<bool> elsewhere{true};
  for (int i = 0; i < 20; ++i) {
    task.start([&, i] {
      const int now = ++running;
      most = std::max(most.load(), now);
      if (std::this_thread::get_id() == caller) elsewhere = false;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      order.push_back(i);  // one task at a time: no lock needed
      --running;
    });
  }
  EXPECT_EQ(task.wait(), "");
  ASSERT_EQ(order.size(), 20u);  // wait() returned after the last task
  for (int i = 0; i < 20; ++i) EXPECT_EQ(order[size_t(i)], i);
  EXPECT_EQ(most.load(), 1);
  EXPECT_TRUE(elsewhere.load());
  task.start([] { throw std::runtime_error("learning failed"); });
  EXPECT_EQ(task.wait(), "learning failed");
  EXPECT_EQ(task.wait(), "");  // reported once
  task.start([] { throw 3; });
  EXPECT_EQ(task.wait(), "unknown exception");
  bool ran = false;
  task.start([&ran] { ran = true; });  // still usable after a throw
  EXPECT_EQ(task.wait(), "");
  EXPECT_TRUE(ran);
}

// The destructor waits for the task in progress.
TEST(BackgroundTask, DestructorWaitsForTheTask) {
  std::atomic<bool> done{false};
  {
    sht_tracker::BackgroundTask task;
    task.start([&done] {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      done = true;
    });
  }
  EXPECT_TRUE(done.load());
}

TEST(FrameBufferBytes, OldestFramesGoToStayUnderTheBound) {
  sht_tracker::FrameBuffer buffer(10, 3000);
  EXPECT_EQ(buffer.push(frameOf(1000, 1)), 0u);
  EXPECT_EQ(buffer.push(frameOf(1000, 2)), 0u);
  EXPECT_EQ(buffer.push(frameOf(1000, 3)), 0u);
  EXPECT_EQ(buffer.bytes(), 3000u);
  EXPECT_EQ(buffer.push(frameOf(1500, 4)), 2u);  // 4500 -> 2500: frames 1 and 2 go
  EXPECT_EQ(buffer.frames().size(), 2u);
  EXPECT_EQ(buffer.frames().front().index, 3u);
  EXPECT_EQ(buffer.bytes(), 2500u);
  EXPECT_EQ(buffer.evictedByBytes(), 2u);
  // A frame larger than the bound stays alone: the newest is always kept.
  EXPECT_EQ(buffer.push(frameOf(5000, 5)), 2u);
  ASSERT_EQ(buffer.frames().size(), 1u);
  EXPECT_EQ(buffer.frames().front().index, 5u);
  EXPECT_EQ(buffer.bytes(), 5000u);
  EXPECT_EQ(buffer.evictedByBytes(), 4u);
  buffer.clear();
  EXPECT_EQ(buffer.bytes(), 0u);
}

TEST(FrameBufferBytes, TheFrameCountAloneIsNotCountedAsEvicted) {
  sht_tracker::FrameBuffer buffer(2, 1 << 20);
  for (uint64_t i = 1; i <= 5; ++i) EXPECT_EQ(buffer.push(frameOf(100, i)), 0u);
  EXPECT_EQ(buffer.frames().size(), 2u);
  EXPECT_EQ(buffer.bytes(), 200u);
  EXPECT_EQ(buffer.evictedByBytes(), 0u);
  // Compressed frames count their compressed bytes.
  sht_tracker::BufferedFrame c;
  auto msg = boost::make_shared<sensor_msgs::CompressedImage>();
  msg->data.assign(77, 0);
  c.compressed = msg;
  EXPECT_EQ(sht_tracker::frameBytes(c), 77u);
  EXPECT_EQ(sht_tracker::FrameBuffer().maxBytes(), size_t(256) << 20);
}

// ---- /diagnostics ----------------------------------------------------------------------------

DiagnosticSnapshot tracking() {
  DiagnosticSnapshot s;
  s.any_frame = true;
  s.seconds_since_frame = 0.05;
  s.status = sht::TrackStatus::kTracking;
  s.confidence = 0.8;
  s.received_since_report = 30;
  return s;
}

TEST(Diagnostics, LevelsFollowTheDocumentedConditions) {
  const DiagnosticThresholds t;
  DiagnosticSnapshot s = tracking();
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).level, DiagnosticStatus::OK);
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).message, "tracking");

  s.status = sht::TrackStatus::kNoTarget;
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).level, DiagnosticStatus::OK);
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).message, "no target (waiting for an init)");

  s = tracking();
  s.status = sht::TrackStatus::kLowConfidence;
  s.confidence = 0.31;
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).level, DiagnosticStatus::WARN);
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).message, "low confidence (0.31)");
  s.status = sht::TrackStatus::kLost;
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).level, DiagnosticStatus::WARN);
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).message, "target lost (confidence 0.31)");

  // Drop rate: at the threshold OK, above it WARN.
  s = tracking();
  s.received_since_report = 10;
  s.dropped_since_report = 5;
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).level, DiagnosticStatus::OK);
  s.dropped_since_report = 6;
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).level, DiagnosticStatus::WARN);
  EXPECT_NE(sht_tracker::summarizeDiagnostics(s, t).message.find("60% of the frames"),
            std::string::npos);

  // ERROR outranks WARN, and names every error.
  s.rejected_since_report = 2;
  s.last_error = "image encoding '32FC1' is not supported";
  s.seconds_since_frame = 7.5;
  const sht_tracker::DiagnosticSummary e = sht_tracker::summarizeDiagnostics(s, t);
  EXPECT_EQ(e.level, DiagnosticStatus::ERROR);
  EXPECT_EQ(e.message,
            "no frame received for 7.5 s (~diagnostics_timeout 5 s); 2 frames rejected since the "
            "last report: image encoding '32FC1' is not supported");

  DiagnosticSnapshot idle;
  idle.seconds_since_frame = 6.0;
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(idle, t).message,
            "no frame received since start-up 6.0 s ago (~diagnostics_timeout 5 s)");
  DiagnosticThresholds patient;
  patient.timeout = 10.0;
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(idle, patient).level, DiagnosticStatus::OK);
}

TEST(Diagnostics, StatusCarriesTheValues) {
  DiagnosticSnapshot s = tracking();
  s.received = 55;
  s.processed = 50;
  s.dropped = 5;
  s.retracked = 3;
  s.last_init_error = "init box 0x0 is smaller than the minimum 2x2";
  diagnostic_updater::DiagnosticStatusWrapper status;
  sht_tracker::fillDiagnostics(s, DiagnosticThresholds(), &status);
  EXPECT_EQ(status.level, DiagnosticStatus::OK);
  std::map<std::string, std::string> values;
  for (const auto& kv : status.values) values[kv.key] = kv.value;
  EXPECT_EQ(values["status"], "tracking");
  EXPECT_EQ(values["frames received"], "55");
  EXPECT_EQ(values["frames processed"], "50");
  EXPECT_EQ(values["frames dropped"], "5");
  EXPECT_EQ(values["frames retracked"], "3");
  EXPECT_EQ(values["last error"], "none");
  EXPECT_EQ(values["last init error"], s.last_init_error);
  EXPECT_EQ(values["last remove error"], "none");
  EXPECT_EQ(values["targets"], "0");
}

TEST(Diagnostics, SeveralTargetsAreNamedByTheirIds) {
  const DiagnosticThresholds t;
  DiagnosticSnapshot s = tracking();
  sht_tracker::TargetDiagnostic one, two;
  one.id = 1;
  one.status = sht::TrackStatus::kTracking;
  one.confidence = 0.8;
  one.track_id = 1;
  two = one;
  two.id = 2;
  // Target 1 alone in the list: the single-target messages.
  s.targets = {one};
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).message, "tracking");
  s.targets = {one, two};
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).level, DiagnosticStatus::OK);
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).message, "tracking targets 1, 2");
  s.targets[1].status = sht::TrackStatus::kLost;
  s.targets[1].confidence = 0.05;
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).level, DiagnosticStatus::WARN);
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).message, "target 2 lost (confidence 0.05)");
  s.targets[0].status = sht::TrackStatus::kLowConfidence;
  s.targets[0].confidence = 0.31;
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).message,
            "target 1 low confidence (0.31); target 2 lost (confidence 0.05)");
  // No target 1: the others still count.
  s.status = sht::TrackStatus::kNoTarget;
  s.targets = {two};
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).message, "tracking target 2");
  s.targets[0].status = sht::TrackStatus::kNoTarget;  // stopped by a frame of a new size
  EXPECT_EQ(sht_tracker::summarizeDiagnostics(s, t).message, "no target (waiting for an init)");

  s.targets = {one, two};
  s.last_remove_error = "no target 7 to remove (targets: 1, 2)";
  diagnostic_updater::DiagnosticStatusWrapper status;
  sht_tracker::fillDiagnostics(s, t, &status);
  std::map<std::string, std::string> values;
  for (const auto& kv : status.values) values[kv.key] = kv.value;
  EXPECT_EQ(values["targets"], "2");
  EXPECT_EQ(values["target 1"], "tracking, confidence 0.800, track 1");
  EXPECT_EQ(values["target 2"], "tracking, confidence 0.800, track 1");
  EXPECT_EQ(values["last remove error"], s.last_remove_error);
}

TEST(Diagnostics, BadThresholdsAreNamed) {
  DiagnosticThresholds t;
  EXPECT_TRUE(t.validate().empty());
  t.timeout = 0.0;
  t.max_drop_rate = 1.5;
  const std::vector<std::string> p = t.validate();
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], "~diagnostics_timeout = 0 is outside [0.01, 1e+06]");
  EXPECT_EQ(p[1], "~diagnostics_max_drop_rate = 1.5 is outside [0, 1]");
  DiagnosticThresholds r;
  r.min_rate = 30.0;
  r.max_rate = 10.0;
  ASSERT_EQ(r.validate().size(), 1u);
  EXPECT_EQ(r.validate()[0], "~diagnostics_max_rate = 10 is below ~diagnostics_min_rate = 30");
}

// ---- debug images ----------------------------------------------------------------------------

TEST(DebugImages, SuperpixelsInTheTemplateColourScoreHigh) {
  // Left half the target's colour, right half another: the template is the left half's.
  cv::Mat img(40, 80, CV_8UC3, cv::Scalar(30, 40, 200));
  img(cv::Rect(40, 0, 40, 40)).setTo(cv::Scalar(200, 120, 20));
  cv::Mat labels(40, 80, CV_32S, cv::Scalar(0));
  labels(cv::Rect(40, 0, 40, 40)).setTo(1);
  const sht::Params params;
  const Eigen::VectorXf templ = sht::softHsvHistogram(
      sht::SuperpixelMatcher::superpixelColours(img(cv::Rect(0, 0, 40, 40)).clone(), params),
      params.histogram_sharpness);
  const std::vector<double> sim = sht_tracker::superpixelSimilarities(img, labels, templ, params);
  ASSERT_EQ(sim.size(), 2u);
  EXPECT_GT(sim[0], 0.99);
  // L_h compares the H, S and V histograms together: a hue far off still shares S and V bins.
  EXPECT_LT(sim[1], 0.9);
}

TEST(DebugImages, SuperpixelImageIsTheFrameWithTheRegionColoured) {
  cv::Mat frame(120, 200, CV_8UC3, cv::Scalar(90, 90, 90));
  frame(cv::Rect(80, 40, 40, 40)).setTo(cv::Scalar(30, 40, 200));
  sht::Params params;
  sht::AffineState s = sht::boxToState(cv::Rect2d(80, 40, 40, 40), params.template_size);
  const sht::TrackResult r = resultAt(s, params.template_size);
  sht::SuperpixelMatcher matcher;
  matcher.init(frame, s, params);
  ASSERT_TRUE(matcher.initialised());
  const cv::Mat out = sht_tracker::drawSuperpixels(frame, r, matcher.histogramTemplate(), params);
  ASSERT_EQ(out.size(), frame.size());
  ASSERT_EQ(out.type(), CV_8UC3);
  const cv::Rect region = sht_tracker::searchRegion(r, frame.size(), params);
  // The box (corners at pixel edges, 79.5 .. 119.5) widened by 3 sigma (8 px) a side.
  EXPECT_EQ(region, cv::Rect(55, 15, 89, 89));
  // Outside the region: the frame dimmed; the target's middle: red (similar), the grey
  // background inside the region: a cooler colour.
  EXPECT_EQ(out.at<cv::Vec3b>(110, 10), cv::Vec3b(36, 36, 36));
  const cv::Vec3b target = out.at<cv::Vec3b>(58, 98), background = out.at<cv::Vec3b>(25, 65);
  EXPECT_GT(int(target[2]), int(target[0]));
  EXPECT_LT(int(background[2]) - int(background[0]), int(target[2]) - int(target[0]));
  // No template, no image.
  EXPECT_TRUE(sht_tracker::drawSuperpixels(frame, r, Eigen::VectorXf(), params).empty());
}

TEST(DebugImages, SaliencyImageMarksTheCandidatesAndTheCase) {
  cv::Mat map(50, 50, CV_32F, cv::Scalar(0.1f));
  cv::Mat binary(50, 50, CV_8U, cv::Scalar(0));
  binary(cv::Rect(10, 10, 10, 10)).setTo(255);
  sht::AffineState s = sht::boxToState(cv::Rect2d(40, 40, 32, 32), 32);
  sht::TrackResult r = resultAt(s, 32);
  sht::AffineState far = s, near = s;
  far.cx = 150.0;
  near.cx = s.cx + 20.0;
  r.candidates = {far, near};
  r.search_case = sht::SearchCase::kLocalAtCandidate;
  const cv::Mat out = sht_tracker::drawSaliency(map, binary, cv::Size(200, 100), r, 32, 0.2, 0.5);
  ASSERT_EQ(out.size(), cv::Size(200, 100));
  ASSERT_EQ(out.type(), CV_8UC3);
  // The near candidate is the chosen one (magenta), the far one yellow.
  const cv::Vec3b chosen = out.at<cv::Vec3b>(int(std::lround(near.cy)), int(std::lround(near.cx - 16)));
  const cv::Vec3b other = out.at<cv::Vec3b>(int(std::lround(far.cy)), int(std::lround(far.cx + 16)));
  EXPECT_EQ(chosen, cv::Vec3b(255, 0, 255));
  EXPECT_EQ(other, cv::Vec3b(0, 255, 255));
  // In case 3 no candidate is the chosen one.
  r.search_case = sht::SearchCase::kLocalAtLast;
  const cv::Mat three = sht_tracker::drawSaliency(map, binary, cv::Size(200, 100), r, 32, 0.2, 0.5);
  EXPECT_EQ(three.at<cv::Vec3b>(int(std::lround(near.cy)), int(std::lround(near.cx - 16))),
            cv::Vec3b(0, 255, 255));
  EXPECT_TRUE(sht_tracker::drawSaliency(cv::Mat(), binary, cv::Size(200, 100), r, 32, 0.2, 0.5)
                  .empty());
}

}  // namespace
