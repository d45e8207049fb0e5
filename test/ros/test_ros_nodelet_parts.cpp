// The nodelet's ROS-free parts without a master: the request queue (the slot, the buffer's byte
// bound, the order of the requests, a stamped init's catch-up), the answer messages built from a
// FrameOutcome, the debug images' plan, the tracking session on real frames, the node's own
// parameters and the answers' side of /diagnostics.
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "background_task.hpp"
#include "debug_images.hpp"
#include "diagnostics.hpp"
#include "messages.hpp"
#include "node_params.hpp"
#include "request_queue.hpp"
#include "tracking_session.hpp"
#include "sht_tracker/geometry.hpp"

namespace {

using sht_tracker::BufferedFrame;
using sht_tracker::FrameOutcome;
using sht_tracker::InitRequest;
using sht_tracker::RequestQueue;
using sht_tracker::TargetAnswer;
using sht_tracker::TrackedObject;
using sht_tracker::Work;

const ros::WallTime kNow(1000.0);

BufferedFrame frameAt(double stamp, size_t bytes = 100) {
  BufferedFrame f;
  f.header.stamp = ros::Time(stamp);
  auto msg = boost::make_shared<sensor_msgs::Image>();
  msg->data.assign(bytes, 0);
  f.image = msg;
  return f;
}

InitRequest boxInit(int id, double stamp) {
  InitRequest r;
  r.id = id;
  r.stamp = stamp > 0.0 ? ros::Time(stamp) : ros::Time();
  geometry_msgs::Point32 a, b;
  a.x = 10.0f;
  a.y = 10.0f;
  b.x = 50.0f;
  b.y = 40.0f;
  r.polygon.points = {a, b};
  return r;
}

std::vector<int> idsOf(const std::vector<InitRequest>& inits) {
  std::vector<int> ids;
  for (const InitRequest& r : inits) ids.push_back(r.id);
  return ids;
}

// ---- request queue ---------------------------------------------------------------------------

TEST(RequestQueue, TheSlotKeepsTheNewestFrameAndCountsTheOthersDropped) {
  RequestQueue q;
  q.start(kNow);
  for (int i = 1; i <= 3; ++i) q.push(frameAt(10.0 + i), kNow);
  const Work w = q.next();
  ASSERT_EQ(w.kind, Work::Kind::kFrame);
  ASSERT_EQ(w.frames.size(), 1u);
  EXPECT_EQ(w.frames[0].index, 3u);  // numbered in arrival order
  EXPECT_EQ(w.frames[0].arrival, kNow);
  const sht_tracker::InputCounters c = q.counters();
  EXPECT_EQ(c.received, 3u);
  EXPECT_EQ(c.dropped, 2u);
  EXPECT_EQ(c.evicted, 0u);
}

TEST(RequestQueue, TheBufferEvictsTheOldestFramesBeyondItsByteBound) {
  RequestQueue q;
  q.configureBuffer(10, 3000);
  q.start(kNow);
  EXPECT_EQ(q.push(frameAt(1.0, 1000), kNow).evicted, 0u);
  EXPECT_EQ(q.push(frameAt(2.0, 1000), kNow).evicted, 0u);
  const sht_tracker::PushResult r = q.push(frameAt(3.0, 2500), kNow);
  EXPECT_EQ(r.evicted, 2u);  // 4500 bytes: the two oldest go
  EXPECT_EQ(r.kept, 1u);
  EXPECT_EQ(r.bytes, 2500u);
  EXPECT_EQ(r.max_bytes, 3000u);
  EXPECT_EQ(q.counters().evicted, 2u);
  // A stamped init of an evicted frame starts on the oldest one kept.
  q.requestInit(boxInit(1, 1.0));
  const Work w = q.next();
  ASSERT_EQ(w.kind, Work::Kind::kCatchUp);
  ASSERT_EQ(w.frames.size(), 1u);
  EXPECT_EQ(w.frames[0].index, 3u);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_NE(w.warnings[0].find("older than the 1 buffered frames"), std::string::npos);
}

TEST(RequestQueue, JobsComeInTheDocumentedOrder) {
  RequestQueue q;
  q.start(kNow);
  q.push(frameAt(1.0), kNow);
  q.requestInit(boxInit(2, 0.0));
  q.requestRemove(3);
  q.requestStop();  // drops the init and the removal
  q.requestRemove(4);
  sht::Params p;
  p.threads = 3;
  q.setParams(p);
  Work w = q.next();
  ASSERT_EQ(w.kind, Work::Kind::kParams);
  EXPECT_EQ(w.params.threads, 3);
  EXPECT_EQ(q.next().kind, Work::Kind::kStop);
  w = q.next();
  ASSERT_EQ(w.kind, Work::Kind::kRemoves);
  EXPECT_EQ(w.removes, (std::map<int, bool>{{4, false}}));
  w = q.next();
  ASSERT_EQ(w.kind, Work::Kind::kFrame);
  EXPECT_TRUE(w.inits.empty());  // ~stop dropped target 2's
  q.shutdown();
  EXPECT_EQ(q.next().kind, Work::Kind::kQuit);
}

TEST(RequestQueue, ANewerInitReplacesAnUnappliedOneAndARemovalCancelsIt) {
  RequestQueue q;
  q.start(kNow);
  InitRequest first = boxInit(1, 0.0), second = boxInit(1, 0.0);
  second.polygon.points[1].x = 60.0f;
  q.requestInit(first);
  q.requestInit(second);
  q.requestInit(boxInit(2, 0.0));
  q.requestRemove(2);
  Work w = q.next();
  ASSERT_EQ(w.kind, Work::Kind::kRemoves);
  EXPECT_EQ(w.removes, (std::map<int, bool>{{2, true}}));  // it cancelled a pending init
  q.push(frameAt(1.0), kNow);
  w = q.next();
  ASSERT_EQ(w.kind, Work::Kind::kFrame);
  ASSERT_EQ(w.inits.size(), 1u);
  EXPECT_EQ(w.inits[0].polygon.points[1].x, 60.0f);
  // The frame could not be read: its inits wait for the next one, unless a newer one came.
  InitRequest newer = boxInit(1, 0.0);
  newer.polygon.points[1].x = 70.0f;
  q.requestInit(newer);
  q.finishFrame(w, false);
  q.push(frameAt(2.0), kNow);
  w = q.next();
  ASSERT_EQ(w.inits.size(), 1u);
  EXPECT_EQ(w.inits[0].polygon.points[1].x, 70.0f);
}

TEST(RequestQueue, AStampedInitCatchesUpFromItsFrameToTheNewest) {
  RequestQueue q;
  q.start(kNow);
  for (int i = 1; i <= 5; ++i) {
    q.push(frameAt(double(i)), kNow);
    if (i < 5) q.finishFrame(q.next(), true);  // frames 1..4 answered
  }
  // Frame 5 waits in the slot. Targets 2 and 3 were drawn on frame 2 (a stamp a little off
  // still matches), target 1's init is for the next frame.
  q.requestInit(boxInit(1, 0.0));
  q.requestInit(boxInit(2, 2.0));
  q.requestInit(boxInit(3, 2.1));
  Work w = q.next();
  ASSERT_EQ(w.kind, Work::Kind::kCatchUp);
  EXPECT_EQ(idsOf(w.inits), (std::vector<int>{2, 3}));
  ASSERT_EQ(w.frames.size(), 4u);
  EXPECT_EQ(w.frames.front().index, 2u);
  EXPECT_EQ(w.frames.back().index, 5u);
  EXPECT_EQ(w.slot_index, 5u);
  EXPECT_TRUE(w.warnings.empty());
  EXPECT_FALSE(q.takeSlot(4));
  EXPECT_TRUE(q.takeSlot(5));  // the catch-up gives frame 5 its first answer
  EXPECT_FALSE(q.takeSlot(5));
  q.finishCatchUp(w, true, true);
  q.push(frameAt(6.0), kNow);
  w = q.next();
  ASSERT_EQ(w.kind, Work::Kind::kFrame);
  EXPECT_EQ(w.frames[0].index, 6u);
  EXPECT_EQ(idsOf(w.inits), (std::vector<int>{1}));
  EXPECT_EQ(q.counters().dropped, 0u);
}

TEST(RequestQueue, ACatchUpOnAnUnreadableFrameRetriesOnTheNextFrame) {
  RequestQueue q;
  q.start(kNow);
  q.push(frameAt(1.0), kNow);
  q.finishFrame(q.next(), true);
  q.requestInit(boxInit(2, 1.0));
  Work w = q.next();
  ASSERT_EQ(w.kind, Work::Kind::kCatchUp);
  q.finishCatchUp(w, false, false);
  q.push(frameAt(2.0), kNow);
  w = q.next();
  ASSERT_EQ(w.kind, Work::Kind::kFrame);  // the init now has stamp zero: this frame
  ASSERT_EQ(w.inits.size(), 1u);
  EXPECT_EQ(w.inits[0].id, 2);
  EXPECT_TRUE(w.inits[0].stamp.isZero());
}

TEST(RequestQueue, RequestErrorsGoWithTheNextFirstAnswerInOrder) {
  RequestQueue q;
  q.start(kNow);
  q.addInitError(1, "bad box");
  q.addInitError(7, "bad quad");
  q.addRemoveError("no target 4");
  q.addRemoveError("no target 5");
  std::vector<sht_tracker::TargetError> errors;
  std::string remove;
  q.takeReportErrors(&errors, &remove);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].id, 1u);
  EXPECT_EQ(errors[1].text, "bad quad");
  EXPECT_EQ(remove, "no target 4; no target 5");
  q.takeReportErrors(&errors, &remove);
  EXPECT_TRUE(errors.empty());
  EXPECT_TRUE(remove.empty());
  sht_tracker::DiagnosticSnapshot s;
  q.fillSnapshot(kNow + ros::WallDuration(2.5), &s);
  EXPECT_EQ(s.last_init_error, "target 7: bad quad");
  EXPECT_EQ(s.last_remove_error, "no target 5");
  EXPECT_FALSE(s.any_frame);
  EXPECT_DOUBLE_EQ(s.seconds_since_frame, 2.5);  // since start-up
}

// ---- the drawing thread's queue ---------------------------------------------------------------

// Up to `capacity` tasks wait or run without holding up start(); the next start() waits until
// the first is done. They run in order, on a thread at the niceness asked for.
TEST(BackgroundTaskQueue, QueuesUpToItsCapacityAtItsNiceness) {
  const int caller_nice = getpriority(PRIO_PROCESS, pid_t(syscall(SYS_gettid)));
  sht_tracker::BackgroundTask task(3, 5);
  std::promise<void> gate;
  std::shared_future<void> open = gate.get_future().share();
  std::vector<int> order;
  std::atomic<int> nice{-100};
  task.start([&, open] {
    nice = getpriority(PRIO_PROCESS, pid_t(syscall(SYS_gettid)));
    open.wait();
    order.push_back(0);
  });
  task.start([&] { order.push_back(1); });
  task.start([&] { order.push_back(2); });  // three queued: start() returned each time
  std::atomic<bool> fourth_queued{false};
  std::thread fourth([&] {
    task.start([&] { order.push_back(3); });
    fourth_queued = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(fourth_queued.load());  // the first still runs: no room
  gate.set_value();
  fourth.join();
  EXPECT_TRUE(fourth_queued.load());
  EXPECT_EQ(task.wait(), "");
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(nice.load(), std::min(19, caller_nice + 5));
}

// ---- answer messages -------------------------------------------------------------------------

sht::TrackResult tracking(double cx, sht::TrackStatus status = sht::TrackStatus::kTracking) {
  sht::TrackResult r;
  r.ok = true;
  r.status = status;
  r.state.cx = cx;
  r.state.cy = 50.0;
  r.state.scale = 1.0;
  r.corners = sht::stateCorners(r.state, 32);
  r.box = sht::stateBox(r.state, 32);
  r.search_case = sht::SearchCase::kLocalAtLast;
  return r;
}

FrameOutcome outcomeOf() {
  FrameOutcome o;
  TargetAnswer one, two, three;
  one.id = 1;
  one.result = tracking(60.0);
  one.updated = true;
  one.track_id = 2;
  two.id = 2;
  two.result = tracking(120.0);
  two.init_frame = true;
  two.track_id = 1;
  three.id = 3;
  three.error = "frame of a new size";
  for (TargetAnswer* a : {&one, &two, &three}) a->frame_size = cv::Size(200, 100);
  o.answers = {one, two, three};
  o.init_errors = {{2, "too small"}, {9, "mirrored"}, {2, "outside"}};
  o.remove_error = "no target 4 to remove";
  o.frames_processed = 10;
  o.frames_rejected = 1;
  o.frames_retracked = 2;
  return o;
}

TEST(Messages, TracksHoldEveryAnswerWithItsErrorsAndTheCounters) {
  std_msgs::Header h;
  h.stamp = ros::Time(5.0);
  const sht_tracker::TrackedObjectArray a = tracksMessage(outcomeOf(), h, 3.5, {20, 4, 1});
  EXPECT_EQ(a.header.stamp, h.stamp);
  EXPECT_FALSE(a.retracked);
  EXPECT_EQ(a.init_error, "target 2: too small; target 9: mirrored; target 2: outside");
  EXPECT_EQ(a.remove_error, "no target 4 to remove");
  ASSERT_EQ(a.objects.size(), 3u);
  const TrackedObject &one = a.objects[0], &two = a.objects[1], &three = a.objects[2];
  EXPECT_EQ(one.target_id, 1u);
  EXPECT_EQ(one.track_id, 2u);
  EXPECT_EQ(one.status, TrackedObject::STATUS_TRACKING);
  EXPECT_EQ(one.search_case, TrackedObject::SEARCH_LOCAL_AT_LAST);
  EXPECT_EQ(one.init_error, "");
  EXPECT_NEAR(one.state.cx, 60.0, 1e-9);
  EXPECT_DOUBLE_EQ(one.queue_ms, 3.5);
  EXPECT_TRUE(two.init_frame);
  EXPECT_EQ(two.search_case, TrackedObject::SEARCH_NONE);  // not updated on this frame
  EXPECT_EQ(two.init_error, "too small; outside");
  EXPECT_EQ(three.status, TrackedObject::STATUS_NO_TARGET);
  EXPECT_EQ(three.error, "frame of a new size");
  for (const TrackedObject& o : a.objects) {
    EXPECT_EQ(o.header.stamp, h.stamp);
    EXPECT_EQ(o.frames_processed, 10u);
    EXPECT_EQ(o.frames_rejected, 1u);
    EXPECT_EQ(o.frames_retracked, 2u);
    EXPECT_EQ(o.frames_received, 20u);
    EXPECT_EQ(o.frames_dropped, 4u);
    EXPECT_EQ(o.frames_evicted, 1u);
    EXPECT_EQ(o.debug_published, 0u);
  }
}

TEST(Messages, TrackIsTargetOnesObjectOrNoTarget) {
  FrameOutcome o = outcomeOf();
  const sht_tracker::TrackedObjectArray a = tracksMessage(o, std_msgs::Header(), 1.0, {});
  EXPECT_TRUE(publishesTrack(o));
  TrackedObject t = trackMessage(o, a, 1.0, {}, true);
  EXPECT_EQ(t, a.objects[0]);  // the overlay bit is the array's business then
  // Without target 1: NO_TARGET with the frame's error and target 1's track id.
  o.answers.erase(o.answers.begin());
  o.frame_error = "unreadable";
  o.target1.id = 1;
  o.target1.track_id = 3;
  const sht_tracker::TrackedObjectArray b = tracksMessage(o, std_msgs::Header(), 1.0, {});
  t = trackMessage(o, b, 1.0, {5, 0, 0}, true);
  EXPECT_EQ(t.target_id, 1u);
  EXPECT_EQ(t.status, TrackedObject::STATUS_NO_TARGET);
  EXPECT_EQ(t.error, "unreadable");
  EXPECT_EQ(t.track_id, 3u);
  EXPECT_EQ(t.frames_received, 5u);
  EXPECT_EQ(t.debug_published, TrackedObject::DEBUG_OVERLAY);
  EXPECT_FALSE(sht_tracker::polygonMessage(t));
  // A catch-up publishes ~track only when it tracked target 1 again.
  o.first = false;
  o.retracked = {2};
  EXPECT_FALSE(publishesTrack(o));
  o.retracked = {2, 1};
  EXPECT_TRUE(publishesTrack(o));
}

TEST(Messages, PolygonAndTrackBoxFollowTheirRules) {
  FrameOutcome o = outcomeOf();
  std_msgs::Header h;
  h.stamp = ros::Time(7.0);
  const sht_tracker::TrackedObjectArray a = tracksMessage(o, h, 1.0, {});
  const auto polygon = sht_tracker::polygonMessage(a.objects[0]);
  ASSERT_TRUE(polygon);
  EXPECT_EQ(polygon->header.stamp, h.stamp);
  ASSERT_EQ(polygon->polygon.points.size(), 4u);
  EXPECT_FLOAT_EQ(polygon->polygon.points[2].x, float(a.objects[0].corners[2].x));
  const auto box = sht_tracker::trackBoxMessage(o, h);
  ASSERT_TRUE(box);
  EXPECT_NEAR(box->rect.center.x, 60.0, 1e-9);
  // Low confidence, or not tracked on this frame: no box.
  o.answers[0].result.status = sht::TrackStatus::kLowConfidence;
  EXPECT_FALSE(sht_tracker::trackBoxMessage(o, h));
  o.answers[0].result.status = sht::TrackStatus::kTracking;
  o.answers[0].updated = false;
  EXPECT_FALSE(sht_tracker::trackBoxMessage(o, h));
  o.answers[0].init_frame = true;
  EXPECT_TRUE(sht_tracker::trackBoxMessage(o, h));
}

TEST(Messages, ProcessingTimeIsTheSameOnBothTopics) {
  const FrameOutcome o = outcomeOf();
  sht_tracker::TrackedObjectArray a = tracksMessage(o, std_msgs::Header(), 1.0, {});
  TrackedObject t = trackMessage(o, a, 1.0, {}, false);
  sht_tracker::setProcessingMs(4.25, &a, &t);
  for (const TrackedObject& m : a.objects) EXPECT_DOUBLE_EQ(m.processing_ms, 4.25);
  EXPECT_DOUBLE_EQ(t.processing_ms, 4.25);
}

// ---- diagnostics state -----------------------------------------------------------------------

TEST(DiagnosticState, KeepsTheLastAnswersAndCountsSinceTheLastReport) {
  sht_tracker::DiagnosticState d;
  const FrameOutcome o = outcomeOf();
  sht_tracker::TrackedObjectArray a = tracksMessage(o, std_msgs::Header(), 1.0, {});
  const TrackedObject t = trackMessage(o, a, 1.0, {}, false);
  d.recordAnswer(a, &t, "");
  sht_tracker::DiagnosticSnapshot s;
  s.received = 20;
  d.report(&s);
  EXPECT_EQ(s.status, sht::TrackStatus::kTracking);
  EXPECT_EQ(s.track_id, 2u);
  EXPECT_EQ(s.processed, 10u);
  ASSERT_EQ(s.targets.size(), 3u);
  EXPECT_EQ(s.targets[2].status, sht::TrackStatus::kNoTarget);
  EXPECT_EQ(s.last_error, "frame of a new size");
  EXPECT_EQ(s.received_since_report, 20u);
  d.removeTarget(1);
  sht_tracker::DiagnosticSnapshot next;
  next.received = 25;
  d.report(&next);
  EXPECT_EQ(next.status, sht::TrackStatus::kNoTarget);
  EXPECT_EQ(next.targets.size(), 2u);
  EXPECT_EQ(next.received_since_report, 5u);
  d.clearTargets();
  d.report(&next);
  EXPECT_TRUE(next.targets.empty());
}

// ---- node parameters -------------------------------------------------------------------------

TEST(NodeParams, BadValuesFallBackToTheirDefaultsAndSayWhy) {
  sht_tracker::NodeParams p;
  EXPECT_TRUE(validateNodeParams(&p).empty());
  p.debug_target = 0;
  p.frame_buffer_size = 5000;
  p.frame_buffer_bytes = 0.5;
  p.thresholds.max_drop_rate = 2.0;
  const std::vector<std::string> errors = validateNodeParams(&p);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0], "~debug_target = 0 is not a target id (ids start at 1); using 1");
  EXPECT_EQ(errors[1], "~frame_buffer_size = 5000 is outside [1, 1000]; using 10");
  EXPECT_EQ(errors[2], "~frame_buffer_bytes = 0.5 is outside [1, 1e13]; using 268435456");
  EXPECT_EQ(errors[3].rfind("diagnostics parameters rejected, the defaults stay in force: "
                            "~diagnostics_max_drop_rate = 2",
                            0),
            0u);
  EXPECT_EQ(p.debug_target, 1);
  EXPECT_EQ(p.frame_buffer_size, 10);
  EXPECT_EQ(p.thresholds.max_drop_rate, sht_tracker::DiagnosticThresholds().max_drop_rate);
}

TEST(NodeParams, UnknownParametersAreTheOnesNeitherTheNodeNorTheCoreHas) {
  const std::vector<std::string> names = {"/t/debug_target", "/t/template_size", "/t/typo",
                                          "/t/sub/anything", "/other/typo"};
  EXPECT_EQ(sht_tracker::unknownParams(names, "/t"), (std::vector<std::string>{"/t/typo"}));
  EXPECT_EQ(sht_tracker::joinIds({}), "none");
  EXPECT_EQ(sht_tracker::joinIds({1, 3}), "1, 3");
}

// ---- tracking session and debug images on real frames ----------------------------------------

std::vector<cv::Mat> bird2(int n) {
  std::vector<cv::Mat> frames;
  for (int i = 1; i <= n; ++i) {
    char name[64];
    std::snprintf(name, sizeof(name), "/test/data/sequences/Bird2/img/%04d.jpg", i);
    frames.push_back(cv::imread(std::string(SHT_SOURCE_DIR) + name, cv::IMREAD_COLOR));
  }
  return frames;
}

BufferedFrame frameOfImage(const cv::Mat& image, double stamp) {
  BufferedFrame f = frameAt(stamp, 0);
  auto msg = boost::make_shared<sensor_msgs::Image>();
  msg->encoding = "bgr8";
  msg->width = uint32_t(image.cols);
  msg->height = uint32_t(image.rows);
  msg->step = uint32_t(image.cols * 3);
  msg->data.assign(image.data, image.data + image.total() * 3);
  f.image = msg;
  return f;
}

InitRequest bird2Init(int id) {
  InitRequest r;
  r.id = id;
  geometry_msgs::Point32 a, b;  // ground truth of frame 1 (82, 218, 69, 73), 1-based
  a.x = 81.0f;
  a.y = 217.0f;
  b.x = 150.0f;
  b.y = 290.0f;
  r.polygon.points = {a, b};
  return r;
}

TEST(TrackingSession, OutcomesOfInitsUpdatesAndACatchUp) {
  ros::Time::init();  // the throttled messages read the clock; no master
  const std::vector<cv::Mat> images = bird2(4);
  ASSERT_FALSE(images.back().empty());
  RequestQueue q;
  q.addInitError(8, "earlier error");
  sht_tracker::TrackingSession s;
  std::string error;
  sht::Params p;
  p.threads = 2;
  ASSERT_TRUE(s.setParams(p, &error)) << error;
  InitRequest bad = bird2Init(2);
  bad.polygon.points[1].x = 81.5f;  // narrower than 2 px
  FrameOutcome o;
  ASSERT_TRUE(s.track(frameOfImage(images[0], 1.0), {bird2Init(1), bad}, nullptr, &q, &o));
  EXPECT_TRUE(o.inits_consumed);
  ASSERT_EQ(o.answers.size(), 1u);
  EXPECT_TRUE(o.answers[0].init_frame);
  EXPECT_EQ(o.answers[0].track_id, 1u);
  EXPECT_EQ(o.answers[0].frame_size, images[0].size());
  ASSERT_EQ(o.init_errors.size(), 2u);  // the earlier one, then this frame's
  EXPECT_EQ(o.init_errors[0].id, 8u);
  EXPECT_EQ(o.init_errors[1].id, 2u);
  EXPECT_EQ(o.frames_processed, 1u);
  s.startLearning(frameOfImage(images[0], 1.0), o.image);

  // Frame 2: target 1 updated; the superpixel stage's template read before the answer.
  FrameOutcome two;
  std::vector<float> histogram;
  ASSERT_TRUE(s.track(frameOfImage(images[1], 2.0), {}, nullptr, &q, &two, 1, &histogram));
  ASSERT_EQ(two.answers.size(), 1u);
  EXPECT_TRUE(two.answers[0].updated);
  EXPECT_NE(two.answers[0].result.status, sht::TrackStatus::kNoTarget);
  EXPECT_FALSE(histogram.empty());
  // Every debug image is planned, and each planned one is drawn.
  sht_tracker::DebugWanted all;
  all.overlay = all.saliency = all.superpixels = true;
  const sht_tracker::DebugPlan plan = planDebugImages(all, frameOfImage(images[1], 2.0), two, 1,
                                                      s.target(1), histogram);
  EXPECT_EQ(debugBits(plan, 0), TrackedObject::DEBUG_OVERLAY | TrackedObject::DEBUG_SALIENCY |
                                    TrackedObject::DEBUG_SUPERPIXELS);
  s.startLearning(frameOfImage(images[1], 2.0), two.image);
  const sht_tracker::DebugImages drawn = drawDebugImages(plan);  // beside the learning
  EXPECT_EQ(drawn.overlay.size(), images[1].size());
  EXPECT_EQ(drawn.saliency.size(), images[1].size());
  EXPECT_EQ(drawn.superpixels.size(), images[1].size());
  // ~debug_target 5 is not tracked: the overlay only.
  const sht_tracker::DebugPlan none =
      planDebugImages(all, frameOfImage(images[1], 2.0), two, 5, nullptr, {});
  EXPECT_TRUE(none.target_missing);
  EXPECT_EQ(debugBits(none, 0), TrackedObject::DEBUG_OVERLAY);

  // A catch-up of target 3 from frame 3: a failed init takes it out, nothing to publish, and
  // its error waits for the next first answer.
  std::vector<int> retrack = {3};
  InitRequest bad3 = bad;
  bad3.id = 3;
  FrameOutcome three;
  EXPECT_FALSE(s.track(frameOfImage(images[2], 3.0), {bad3}, &retrack, &q, &three));
  EXPECT_TRUE(retrack.empty());
  std::vector<sht_tracker::TargetError> waiting;
  std::string remove;
  q.takeReportErrors(&waiting, &remove);
  ASSERT_EQ(waiting.size(), 1u);
  EXPECT_EQ(waiting[0].id, 3u);
  // A catch-up that inits target 3 tracks it alone and counts as retracked.
  retrack = {3};
  ASSERT_TRUE(s.track(frameOfImage(images[2], 3.0), {bird2Init(3)}, &retrack, &q, &three));
  EXPECT_FALSE(three.first);
  ASSERT_EQ(three.answers.size(), 1u);
  EXPECT_EQ(three.answers[0].id, 3);
  EXPECT_EQ(three.frames_retracked, 1u);
  EXPECT_EQ(three.frames_processed, 2u);
  // An unreadable frame: every target keeps its last estimate, with the error.
  BufferedFrame unreadable = frameAt(4.0, 10);
  FrameOutcome four;
  ASSERT_TRUE(s.track(unreadable, {}, nullptr, &q, &four));
  EXPECT_FALSE(four.frame_error.empty());
  ASSERT_EQ(four.answers.size(), 2u);
  EXPECT_EQ(four.answers[0].error, four.frame_error);
  EXPECT_NEAR(four.answers[0].result.state.cx, two.answers[0].result.state.cx, 1e-9);
  EXPECT_EQ(four.frames_rejected, 1u);
  EXPECT_TRUE(s.remove(3));
  EXPECT_FALSE(s.remove(3));
  EXPECT_EQ(s.ids(), (std::vector<int>{1}));
}

}  // namespace
