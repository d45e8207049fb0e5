// The nodelet's message conversions, frame buffer and debug images, without a ROS master:
// every encoding the nodelet documents, every rejection it promises, exact pixel checks.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "conversions.hpp"
#include "frame_buffer.hpp"
#include "overlay.hpp"
#include "sht_tracker/geometry.hpp"

namespace {

using sht_tracker::compressedToMat;
using sht_tracker::imageToMat;

// A 5x3 BGR pattern with distinct values in every channel.
cv::Mat pattern() {
  cv::Mat m(3, 5, CV_8UC3);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(uint8_t(10 * x + y), uint8_t(100 + 7 * x + 3 * y),
                                        uint8_t(250 - 11 * x - 5 * y));
    }
  }
  return m;
}

sensor_msgs::Image message(const cv::Mat& m, const std::string& encoding, size_t padding = 0) {
  sensor_msgs::Image msg;
  msg.width = uint32_t(m.cols);
  msg.height = uint32_t(m.rows);
  msg.encoding = encoding;
  msg.step = uint32_t(m.cols * m.elemSize() + padding);
  msg.data.assign(size_t(msg.step) * msg.height, 0xEE);
  for (int y = 0; y < m.rows; ++y) {
    std::memcpy(&msg.data[size_t(y) * msg.step], m.ptr(y), m.cols * m.elemSize());
  }
  return msg;
}

bool equal(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

TEST(ImageToMat, Bgr8IsWrappedWithoutACopy) {
  const sensor_msgs::Image msg = message(pattern(), "bgr8");
  cv::Mat out;
  std::string error;
  ASSERT_TRUE(imageToMat(msg, &out, &error)) << error;
  EXPECT_TRUE(equal(out, pattern()));
  EXPECT_EQ(out.data, msg.data.data());
}

TEST(ImageToMat, ColourEncodingsBecomeTheSameBgr) {
  const cv::Mat bgr = pattern();
  cv::Mat rgb, bgra, rgba;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
  const std::vector<std::pair<std::string, cv::Mat>> cases = {
      {"rgb8", rgb}, {"bgra8", bgra}, {"rgba8", rgba}, {"8UC3", bgr}, {"8UC4", bgra}};
  for (const auto& c : cases) {
    const sensor_msgs::Image msg = message(c.second, c.first);  // bgr8-like data is wrapped
    cv::Mat out;
    std::string error;
    ASSERT_TRUE(imageToMat(msg, &out, &error)) << c.first << ": " << error;
    EXPECT_TRUE(equal(out, bgr)) << c.first;
  }
}

TEST(ImageToMat, RowPaddingIsHonoured) {
  const sensor_msgs::Image msg = message(pattern(), "bgr8", 7);
  cv::Mat out;
  std::string error;
  ASSERT_TRUE(imageToMat(msg, &out, &error)) << error;
  EXPECT_TRUE(equal(out, pattern()));
}

TEST(ImageToMat, GreyEncodingsStayGrey) {
  cv::Mat grey;
  cv::cvtColor(pattern(), grey, cv::COLOR_BGR2GRAY);
  for (const char* e : {"mono8", "8UC1"}) {
    const sensor_msgs::Image msg = message(grey, e);
    cv::Mat out;
    std::string error;
    ASSERT_TRUE(imageToMat(msg, &out, &error)) << e << ": " << error;
    EXPECT_TRUE(equal(out, grey)) << e;
  }
}

TEST(ImageToMat, SixteenBitIsScaledBy257InEitherByteOrder) {
  cv::Mat grey, grey16;
  cv::cvtColor(pattern(), grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(grey16, CV_16U, 257.0);  // v·257 maps back to exactly v
  for (const char* e : {"mono16", "16UC1"}) {
    cv::Mat out;
    std::string error;
    ASSERT_TRUE(imageToMat(message(grey16, e), &out, &error)) << e << ": " << error;
    EXPECT_TRUE(equal(out, grey)) << e;
  }
  // Big-endian data: swap the bytes of every sample and say so.
  sensor_msgs::Image be = message(grey16, "mono16");
  for (size_t i = 0; i + 1 < be.data.size(); i += 2) std::swap(be.data[i], be.data[i + 1]);
  be.is_bigendian = 1;
  cv::Mat out;
  std::string error;
  ASSERT_TRUE(imageToMat(be, &out, &error)) << error;
  EXPECT_TRUE(equal(out, grey));

  cv::Mat bgr16, rgb16;
  pattern().convertTo(bgr16, CV_16U, 257.0);
  cv::cvtColor(bgr16, rgb16, cv::COLOR_BGR2RGB);
  ASSERT_TRUE(imageToMat(message(bgr16, "bgr16"), &out, &error)) << error;
  EXPECT_TRUE(equal(out, pattern()));
  ASSERT_TRUE(imageToMat(message(rgb16, "rgb16"), &out, &error)) << error;
  EXPECT_TRUE(equal(out, pattern()));
}

TEST(ImageToMat, BayerIsDemosaicedLikeCvBridge) {
  cv::Mat raw(6, 8, CV_8UC1);
  cv::randu(raw, 0, 256);  // cv::theRNG's fixed default state: deterministic
  cv::Mat expected, out;
  cv::cvtColor(raw, expected, cv::COLOR_BayerBG2BGR);  // cv_bridge's mapping of bayer_rggb8
  std::string error;
  ASSERT_TRUE(imageToMat(message(raw, "bayer_rggb8"), &out, &error)) << error;
  EXPECT_TRUE(equal(out, expected));
}

TEST(ImageToMat, RejectsUnsupportedEncodingsNamingThemAndTheList) {
  for (const char* e : {"32FC1", "yuv422", "16UC3", "", "jpeg"}) {
    sensor_msgs::Image msg = message(pattern(), "bgr8");
    msg.encoding = e;
    cv::Mat out;
    std::string error;
    EXPECT_FALSE(imageToMat(msg, &out, &error)) << e;
    EXPECT_NE(error.find(std::string("'") + e + "'"), std::string::npos) << error;
    EXPECT_NE(error.find("bgr8, rgb8"), std::string::npos) << error;
  }
}

TEST(ImageToMat, RejectsEmptyShortAndInconsistentImages) {
  cv::Mat out;
  std::string error;
  sensor_msgs::Image empty;
  empty.encoding = "bgr8";
  EXPECT_FALSE(imageToMat(empty, &out, &error));
  EXPECT_NE(error.find("empty image"), std::string::npos) << error;

  sensor_msgs::Image short_step = message(pattern(), "bgr8");
  short_step.step = 14;  // 5 pixels need 15 bytes
  EXPECT_FALSE(imageToMat(short_step, &out, &error));
  EXPECT_NE(error.find("step 14"), std::string::npos) << error;

  sensor_msgs::Image short_data = message(pattern(), "bgr8");
  short_data.data.resize(short_data.data.size() - 1);
  EXPECT_FALSE(imageToMat(short_data, &out, &error));
  EXPECT_NE(error.find("44 bytes"), std::string::npos) << error;

  sensor_msgs::Image huge = message(pattern(), "bgr8");
  huge.width = 1u << 20;
  EXPECT_FALSE(imageToMat(huge, &out, &error));
  EXPECT_NE(error.find("exceeds"), std::string::npos) << error;
}

sensor_msgs::CompressedImage compressed(const cv::Mat& m, const std::string& ext) {
  std::vector<uint8_t> data;
  EXPECT_TRUE(cv::imencode(ext, m, data));
  sensor_msgs::CompressedImage msg;
  msg.format = ext == ".png" ? "bgr8; png compressed bgr8" : "bgr8; jpeg compressed bgr8";
  msg.data = data;
  return msg;
}

TEST(CompressedToMat, DecodesLikeImreadUnchanged) {
  cv::Mat out;
  std::string error;
  ASSERT_TRUE(compressedToMat(compressed(pattern(), ".png"), &out, &error)) << error;
  EXPECT_TRUE(equal(out, pattern()));

  const sensor_msgs::CompressedImage jpeg = compressed(pattern(), ".jpg");
  ASSERT_TRUE(compressedToMat(jpeg, &out, &error)) << error;
  EXPECT_TRUE(equal(out, cv::imdecode(jpeg.data, cv::IMREAD_UNCHANGED)));

  cv::Mat grey, bgra, grey16;
  cv::cvtColor(pattern(), grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(pattern(), bgra, cv::COLOR_BGR2BGRA);
  grey.convertTo(grey16, CV_16U, 257.0);
  ASSERT_TRUE(compressedToMat(compressed(grey, ".png"), &out, &error)) << error;
  EXPECT_TRUE(equal(out, grey));
  ASSERT_TRUE(compressedToMat(compressed(bgra, ".png"), &out, &error)) << error;
  EXPECT_TRUE(equal(out, pattern()));
  ASSERT_TRUE(compressedToMat(compressed(grey16, ".png"), &out, &error)) << error;
  EXPECT_TRUE(equal(out, grey));
}

TEST(CompressedToMat, RejectsEmptyAndUndecodableData) {
  cv::Mat out;
  std::string error;
  sensor_msgs::CompressedImage msg;
  msg.format = "jpeg";
  EXPECT_FALSE(compressedToMat(msg, &out, &error));
  EXPECT_NE(error.find("empty compressed image"), std::string::npos) << error;
  msg.data = {1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_FALSE(compressedToMat(msg, &out, &error));
  EXPECT_NE(error.find("could not be decoded"), std::string::npos) << error;
  // A JPEG cut short must not crash either (decoders may return a partial image or nothing).
  sensor_msgs::CompressedImage cut = compressed(pattern(), ".jpg");
  cut.data.resize(cut.data.size() / 3);
  compressedToMat(cut, &out, &error);
}

geometry_msgs::Polygon polygon(const std::vector<cv::Point2d>& pts) {
  geometry_msgs::Polygon p;
  for (const cv::Point2d& q : pts) {
    geometry_msgs::Point32 r;
    r.x = float(q.x);
    r.y = float(q.y);
    p.points.push_back(r);
  }
  return p;
}

TEST(PolygonToInit, TwoPointsAreOppositeBoxCornersInAnyOrder) {
  sht_tracker::InitTarget t;
  std::string error;
  ASSERT_TRUE(sht_tracker::polygonToInit(polygon({{150, 290}, {81, 217}}), 32, &t, &error));
  EXPECT_FALSE(t.has_state);
  EXPECT_EQ(t.box, cv::Rect2d(81, 217, 69, 73));
}

TEST(PolygonToInit, FourCornersGiveBackTheStateThatDrewThem) {
  sht::AffineState s;
  s.cx = 200.5;
  s.cy = 120.25;
  s.rotation = 0.3;
  s.scale = 1.7;
  s.aspect = 0.6;
  s.skew = 0.1;
  const auto corners = sht::stateCorners(s, 32);
  sht_tracker::InitTarget t;
  std::string error;
  ASSERT_TRUE(sht_tracker::polygonToInit(polygon({corners[0], corners[1], corners[2], corners[3]}),
                                         32, &t, &error))
      << error;
  ASSERT_TRUE(t.has_state);
  // Point32 carries float coordinates: about 1e-5 px of rounding.
  EXPECT_NEAR(t.state.cx, s.cx, 1e-4);
  EXPECT_NEAR(t.state.cy, s.cy, 1e-4);
  EXPECT_NEAR(t.state.rotation, s.rotation, 1e-5);
  EXPECT_NEAR(t.state.scale, s.scale, 1e-5);
  EXPECT_NEAR(t.state.aspect, s.aspect, 1e-5);
  EXPECT_NEAR(t.state.skew, s.skew, 1e-5);
}

TEST(PolygonToInit, RejectsBadPolygonsWithTheReason) {
  sht_tracker::InitTarget t;
  std::string error;
  EXPECT_FALSE(sht_tracker::polygonToInit(polygon({{10, 10}, {10, 40}}), 32, &t, &error));
  EXPECT_NE(error.find("0x30 is smaller than the minimum 2x2"), std::string::npos) << error;
  EXPECT_FALSE(sht_tracker::polygonToInit(polygon({{1, 1}, {5, 5}, {9, 1}}), 32, &t, &error));
  EXPECT_NE(error.find("has 3 points"), std::string::npos) << error;
  EXPECT_FALSE(sht_tracker::polygonToInit(polygon({}), 32, &t, &error));
  EXPECT_NE(error.find("has 0 points"), std::string::npos) << error;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(sht_tracker::polygonToInit(polygon({{nan, 1}, {5, 5}}), 32, &t, &error));
  EXPECT_NE(error.find("non-finite"), std::string::npos) << error;
  // Mirrored (counter-clockwise on the image) and collinear quadrilaterals.
  EXPECT_FALSE(
      sht_tracker::polygonToInit(polygon({{0, 0}, {0, 10}, {10, 10}, {10, 0}}), 32, &t, &error));
  EXPECT_NE(error.find("degenerate or mirrored"), std::string::npos) << error;
  EXPECT_FALSE(
      sht_tracker::polygonToInit(polygon({{0, 0}, {5, 5}, {10, 10}, {15, 15}}), 32, &t, &error));
}

TEST(TargetInit, IdsStartAtOneAndFitAnInt) {
  int id = 0;
  std::string error;
  EXPECT_TRUE(sht_tracker::targetIdFromMsg(1, &id, &error));
  EXPECT_EQ(id, 1);
  EXPECT_TRUE(sht_tracker::targetIdFromMsg(2147483647u, &id, &error));
  EXPECT_EQ(id, 2147483647);
  id = 5;
  EXPECT_FALSE(sht_tracker::targetIdFromMsg(0, &id, &error));
  EXPECT_EQ(error, "target id 0 is not valid (ids are 1 .. 2147483647)");
  EXPECT_EQ(id, 5);  // unchanged
  EXPECT_FALSE(sht_tracker::targetIdFromMsg(2147483648u, &id, &error));
  EXPECT_EQ(error, "target id 2147483648 is not valid (ids are 1 .. 2147483647)");
}

TEST(TargetInit, DecodesTheIdAndThePolygonLikeInit) {
  sht_tracker::TargetInit msg;
  msg.id = 2;
  msg.polygon = polygon({{150, 290}, {81, 217}});
  int id = 0;
  sht_tracker::InitTarget t;
  std::string error;
  ASSERT_TRUE(sht_tracker::targetInitToInit(msg, 32, &id, &t, &error)) << error;
  EXPECT_EQ(id, 2);
  EXPECT_FALSE(t.has_state);
  EXPECT_EQ(t.box, cv::Rect2d(81, 217, 69, 73));
  // Every polygon rejection of ~init, the id checked first.
  msg.polygon = polygon({{1, 1}, {5, 5}, {9, 1}});
  EXPECT_FALSE(sht_tracker::targetInitToInit(msg, 32, &id, &t, &error));
  EXPECT_NE(error.find("init polygon has 3 points"), std::string::npos) << error;
  const double inf = std::numeric_limits<double>::infinity();
  msg.polygon = polygon({{1, 1}, {inf, 5}});
  EXPECT_FALSE(sht_tracker::targetInitToInit(msg, 32, &id, &t, &error));
  EXPECT_EQ(error, "init polygon point 1 has a non-finite coordinate");
  msg.id = 0;
  EXPECT_FALSE(sht_tracker::targetInitToInit(msg, 32, &id, &t, &error));
  EXPECT_EQ(error, "target id 0 is not valid (ids are 1 .. 2147483647)");
}

TEST(RoiToInit, TakesTheBoxAndRejectsZeroSize) {
  sensor_msgs::RegionOfInterest roi;
  roi.x_offset = 81;
  roi.y_offset = 217;
  roi.width = 69;
  roi.height = 73;
  sht_tracker::InitTarget t;
  std::string error;
  ASSERT_TRUE(sht_tracker::roiToInit(roi, &t, &error));
  EXPECT_EQ(t.box, cv::Rect2d(81, 217, 69, 73));
  roi.width = 0;
  EXPECT_FALSE(sht_tracker::roiToInit(roi, &t, &error));
  EXPECT_NE(error.find("0x73 is smaller"), std::string::npos) << error;
}

TEST(ClippedRoi, ClipsAndRoundsOutwards) {
  const cv::Size size(100, 50);
  sensor_msgs::RegionOfInterest r = sht_tracker::clippedRoi(cv::Rect2d(10.5, 5.2, 20, 10), size);
  EXPECT_EQ(r.x_offset, 10u);
  EXPECT_EQ(r.y_offset, 5u);
  EXPECT_EQ(r.width, 21u);   // 10 .. ceil(30.5) = 31
  EXPECT_EQ(r.height, 11u);  // 5 .. ceil(15.2) = 16
  r = sht_tracker::clippedRoi(cv::Rect2d(-10, 40, 30, 30), size);
  EXPECT_EQ(r.x_offset, 0u);
  EXPECT_EQ(r.y_offset, 40u);
  EXPECT_EQ(r.width, 20u);
  EXPECT_EQ(r.height, 10u);
  r = sht_tracker::clippedRoi(cv::Rect2d(200, 10, 5, 5), size);
  EXPECT_EQ(r.width, 0u);
  EXPECT_EQ(r.height, 0u);
  r = sht_tracker::clippedRoi(cv::Rect2d(std::nan(""), 10, 5, 5), size);
  EXPECT_EQ(r.width, 0u);
}

TEST(FillTrackedObject, CopiesTheResultAndClipsTheBox) {
  sht::TrackResult r;
  r.status = sht::TrackStatus::kLowConfidence;
  r.search_case = sht::SearchCase::kLocalAtCandidate;
  r.state.cx = 95;
  r.state.cy = 20;
  r.state.scale = 0.5;
  r.corners = sht::stateCorners(r.state, 32);
  r.box = sht::stateBox(r.state, 32);
  r.confidence = 0.3;
  r.recovery_search = true;
  r.mirrored = true;
  r.candidates.resize(2);
  r.timings_ms["total"] = 12.5;
  sht_tracker::TrackedObject msg;
  sht_tracker::fillTrackedObject(r, cv::Size(100, 50), true, &msg);
  EXPECT_EQ(msg.status, sht_tracker::TrackedObject::STATUS_LOW_CONFIDENCE);
  EXPECT_EQ(msg.search_case, sht_tracker::TrackedObject::SEARCH_LOCAL_AT_CANDIDATE);
  EXPECT_EQ(msg.confidence, 0.3);
  EXPECT_TRUE(msg.recovery_search);
  EXPECT_TRUE(msg.mirrored);
  EXPECT_EQ(msg.state.cx, 95.0);
  EXPECT_EQ(msg.corners[2].x, r.corners[2].x);
  EXPECT_EQ(msg.box.width, 16.0);
  EXPECT_EQ(msg.roi.x_offset + msg.roi.width, 100u);  // clipped at the right edge
  EXPECT_EQ(msg.candidates.size(), 2u);
  ASSERT_EQ(msg.stage_names.size(), 1u);
  EXPECT_EQ(msg.stage_names[0], "total");
  EXPECT_EQ(msg.stage_ms[0], 12.5);

  sht_tracker::fillTrackedObject(r, cv::Size(100, 50), false, &msg);
  EXPECT_EQ(msg.box.width, 0.0);
  EXPECT_EQ(msg.roi.width, 0u);
  EXPECT_EQ(msg.state.cx, 0.0);
}

sht_tracker::BufferedFrame frameAt(double t, uint64_t index) {
  sht_tracker::BufferedFrame f;
  f.index = index;
  f.header.stamp = ros::Time(t);
  return f;
}

TEST(FrameBuffer, KeepsTheNewestFramesAndFindsStamps) {
  sht_tracker::FrameBuffer buffer(3);
  size_t pos = 99;
  EXPECT_EQ(buffer.find(ros::Time(1.0), &pos), sht_tracker::FrameBuffer::Match::kEmpty);
  for (int i = 0; i < 5; ++i) buffer.push(frameAt(100.0 + 0.1 * i, uint64_t(i + 1)));
  ASSERT_EQ(buffer.frames().size(), 3u);
  EXPECT_EQ(buffer.frames().front().index, 3u);  // 100.2, 100.3, 100.4 remain
  EXPECT_EQ(buffer.find(ros::Time(100.3), &pos), sht_tracker::FrameBuffer::Match::kFound);
  EXPECT_EQ(pos, 1u);
  EXPECT_EQ(buffer.find(ros::Time(100.33), &pos), sht_tracker::FrameBuffer::Match::kFound);
  EXPECT_EQ(pos, 1u);
  // Within half a frame interval beyond the ends still matches the end frame.
  EXPECT_EQ(buffer.find(ros::Time(100.44), &pos), sht_tracker::FrameBuffer::Match::kFound);
  EXPECT_EQ(pos, 2u);
  EXPECT_EQ(buffer.find(ros::Time(100.46), &pos), sht_tracker::FrameBuffer::Match::kNewer);
  EXPECT_EQ(buffer.find(ros::Time(100.1), &pos), sht_tracker::FrameBuffer::Match::kOlder);
  EXPECT_EQ(pos, 0u);
}

TEST(FrameBuffer, ASingleFrameMatchesOnlyItsOwnStamp) {
  sht_tracker::FrameBuffer buffer(10);
  buffer.push(frameAt(5.0, 1));
  size_t pos = 9;
  EXPECT_EQ(buffer.find(ros::Time(5.0), &pos), sht_tracker::FrameBuffer::Match::kFound);
  EXPECT_EQ(pos, 0u);
  EXPECT_EQ(buffer.find(ros::Time(5.01), &pos), sht_tracker::FrameBuffer::Match::kNewer);
  EXPECT_EQ(buffer.find(ros::Time(4.99), &pos), sht_tracker::FrameBuffer::Match::kOlder);
}

TEST(Overlay, DrawsOnAColourCopyOfAnyFrame) {
  cv::Mat grey(40, 60, CV_8UC1, cv::Scalar(0));
  sht::TrackResult r;
  r.status = sht::TrackStatus::kTracking;
  r.state.cx = 30;
  r.state.cy = 20;
  r.state.scale = 0.5;
  r.corners = sht::stateCorners(r.state, 32);
  const cv::Mat out = sht_tracker::drawOverlay(grey, r, true);
  ASSERT_EQ(out.type(), CV_8UC3);
  ASSERT_EQ(out.size(), grey.size());
  EXPECT_EQ(out.at<cv::Vec3b>(28, 30), cv::Vec3b(0, 0, 255));  // bottom edge of the box, red
  EXPECT_EQ(cv::countNonZero(grey), 0);                        // input untouched
}

TEST(Overlay, SeveralTargetsInTheirStatusColoursWithTheirIds) {
  cv::Mat grey(100, 120, CV_8UC1, cv::Scalar(0));
  // 16x16 boxes centred at (cx, 65): 57..73 high; a candidate below each.
  auto target = [](int id, double cx, sht::TrackStatus status) {
    sht_tracker::OverlayTarget t;
    t.id = id;
    t.has_estimate = true;
    t.result.status = status;
    t.result.state.cx = cx;
    t.result.state.cy = 65;
    t.result.state.scale = 0.5;
    t.result.corners = sht::stateCorners(t.result.state, 32);
    sht::AffineState c;
    c.cx = cx;
    c.cy = 88;
    t.result.candidates = {c};
    return t;
  };
  std::vector<sht_tracker::OverlayTarget> targets = {
      target(1, 30, sht::TrackStatus::kTracking), target(2, 90, sht::TrackStatus::kLost)};
  const cv::Mat out = sht_tracker::drawTargetsOverlay(grey, targets, 2);
  ASSERT_EQ(out.type(), CV_8UC3);
  ASSERT_EQ(out.size(), grey.size());
  EXPECT_EQ(out.at<cv::Vec3b>(73, 30), cv::Vec3b(0, 0, 255));      // target 1: red
  EXPECT_EQ(out.at<cv::Vec3b>(73, 90), cv::Vec3b(128, 128, 128));  // target 2: grey (lost)
  EXPECT_EQ(out.at<cv::Vec3b>(88, 90), cv::Vec3b(255, 0, 255));    // target 2's candidate
  EXPECT_EQ(out.at<cv::Vec3b>(88, 30), cv::Vec3b(0, 0, 0));        // not target 1's
  // Each id just above its box's top-left corner (22, 57): the single-target overlay leaves
  // that black.
  const cv::Rect above1(22, 44, 10, 8), above2(82, 44, 10, 8);
  EXPECT_GT(cv::countNonZero(out(above1).reshape(1)), 0);
  EXPECT_GT(cv::countNonZero(out(above2).reshape(1)), 0);
  EXPECT_EQ(cv::countNonZero(
                sht_tracker::drawOverlay(grey, targets[0].result, true)(above1).reshape(1)),
            0);
  // A status line per target: the second one's row is drawn; with one target it is not.
  const cv::Rect second_line(5, 26, 60, 8);
  EXPECT_GT(cv::countNonZero(out(second_line).reshape(1)), 0);
  targets.resize(1);
  const cv::Mat one = sht_tracker::drawTargetsOverlay(grey, targets, 0);
  EXPECT_EQ(cv::countNonZero(one(second_line).reshape(1)), 0);
  EXPECT_EQ(one.at<cv::Vec3b>(88, 30), cv::Vec3b(0, 0, 0));  // candidates of no target
  // Without an estimate, only the status line.
  targets[0].has_estimate = false;
  const cv::Mat none = sht_tracker::drawTargetsOverlay(grey, targets, 1);
  EXPECT_EQ(cv::countNonZero(none(cv::Rect(0, 30, 120, 70)).reshape(1)), 0);
  EXPECT_GT(cv::countNonZero(none(cv::Rect(0, 0, 120, 20)).reshape(1)), 0);
  EXPECT_EQ(cv::countNonZero(grey), 0);  // input untouched
}

TEST(Overlay, SaliencyIsScaledByItsMaximumAndResized) {
  cv::Mat map(2, 2, CV_32F);
  map.at<float>(0, 0) = 0.0f;
  map.at<float>(0, 1) = 0.5f;
  map.at<float>(1, 0) = 1.0f;
  map.at<float>(1, 1) = 2.0f;
  const cv::Mat same = sht_tracker::saliencyToMono8(map, cv::Size(2, 2));
  ASSERT_EQ(same.type(), CV_8UC1);
  EXPECT_EQ(same.at<uint8_t>(1, 1), 255);
  EXPECT_EQ(same.at<uint8_t>(1, 0), 128);  // 1.0 · 255/2 = 127.5, cvRound: 128
  EXPECT_EQ(sht_tracker::saliencyToMono8(map, cv::Size(20, 10)).size(), cv::Size(20, 10));
  EXPECT_TRUE(sht_tracker::saliencyToMono8(cv::Mat(), cv::Size(20, 10)).empty());
  EXPECT_TRUE(sht_tracker::superpixelsToBgr8(cv::Mat()).empty());
  EXPECT_EQ(sht_tracker::superpixelsToBgr8(cv::Mat(4, 4, CV_8UC1, cv::Scalar(3))).type(), CV_8UC3);
}

}  // namespace
