// Sequence tests on the bundled real OTB sequence Bird2 (test/data/sequences/SOURCE.md):
// determinism, input rejection and a mean-IoU floor set from measurement.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "metrics.hpp"
#include "params_io.hpp"
#include "sequence.hpp"
#include "sht_tracker/tracker.hpp"

namespace {

const std::string kBird2 = std::string(SHT_TEST_DATA) + "/sequences/Bird2";

struct TrackRun {
  std::vector<cv::Rect2d> boxes;  // 1-based, like the ground truth
  std::vector<double> confidences;
  sht::Scores scores;
};

TrackRun track(const sht::Params& params, int max_frames = 1 << 30) {
  std::vector<sht::Sequence> seqs;
  std::string err;
  EXPECT_TRUE(sht::loadSequences(kBird2, "", &seqs, &err)) << err;
  TrackRun run;
  if (seqs.empty()) return run;
  const sht::Sequence& seq = seqs[0];
  sht::Tracker tracker(params);
  const int n = std::min<int>(max_frames, static_cast<int>(seq.frames.size()));
  for (int f = 0; f < n; ++f) {
    const cv::Mat frame = cv::imread(seq.frames[static_cast<size_t>(f)]);
    if (f == 0) {
      const cv::Rect2d& g = seq.groundtruth[0];
      const sht::TrackResult r = tracker.init(frame, cv::Rect2d(g.x - 1, g.y - 1, g.width, g.height));
      EXPECT_TRUE(r.ok) << r.error;
      run.boxes.push_back(g);
      run.confidences.push_back(r.confidence);
    } else {
      const sht::TrackResult r = tracker.update(frame);
      EXPECT_TRUE(r.ok) << r.error;
      run.boxes.emplace_back(r.box.x + 1, r.box.y + 1, r.box.width, r.box.height);
      run.confidences.push_back(r.confidence);
    }
  }
  std::vector<cv::Rect2d> truth(seq.groundtruth.begin(), seq.groundtruth.begin() + n);
  run.scores = sht::scoreTrack(run.boxes, truth);
  return run;
}

}  // namespace

TEST(SequenceTracking, SameSeedSameOutputTwice) {
  const sht::Params params;
  const TrackRun a = track(params, 30);
  const TrackRun b = track(params, 30);
  ASSERT_EQ(a.boxes.size(), 30u);
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  for (size_t i = 0; i < a.boxes.size(); ++i) {
    EXPECT_EQ(a.boxes[i].x, b.boxes[i].x) << "frame " << i;
    EXPECT_EQ(a.boxes[i].y, b.boxes[i].y) << "frame " << i;
    EXPECT_EQ(a.boxes[i].width, b.boxes[i].width) << "frame " << i;
    EXPECT_EQ(a.confidences[i], b.confidences[i]) << "frame " << i;
  }
}

void expectSameRun(const TrackRun& a, const TrackRun& b, const std::string& what) {
  ASSERT_EQ(a.boxes.size(), b.boxes.size()) << what;
  for (size_t i = 0; i < a.boxes.size(); ++i) {
    EXPECT_EQ(a.boxes[i], b.boxes[i]) << what << ", frame " << i;
    EXPECT_EQ(a.confidences[i], b.confidences[i]) << what << ", frame " << i;
  }
}

// Params::threads splits a frame's work over a pool; every value gives the boxes of one thread,
// bit for bit (the whole bundled Bird2, defaults; with the translation filter off the global
// search runs alone and splits its own work).
TEST(SequenceTracking, ThreadsGiveTheBoxesOfOneThread) {
  for (const bool filter : {true, false}) {
    sht::Params one;
    one.use_translation_filter = filter;
    const TrackRun a = track(one);
    ASSERT_EQ(a.boxes.size(), 99u);
    for (const int threads : {2, 3}) {
      sht::Params p = one;
      p.threads = threads;
      expectSameRun(a, track(p), "threads " + std::to_string(threads) +
                                     (filter ? "" : ", translation filter off"));
    }
  }
}

// answer() then learn() is update() in two halves: the same boxes, confidences and statuses
// whether learn() is called at once, left to the next answer() (with a const reader of the
// models in between, which does not learn), or run first by setParams; on one and two threads.
TEST(SequenceTracking, AnswerThenLearnGivesTheBoxesOfUpdate) {
  std::vector<sht::Sequence> seqs;
  std::string err;
  ASSERT_TRUE(sht::loadSequences(kBird2, "", &seqs, &err)) << err;
  const sht::Sequence& seq = seqs[0];
  for (const int threads : {1, 2}) {
    sht::Params params;
    params.threads = threads;
    const TrackRun reference = track(params);
    ASSERT_EQ(reference.boxes.size(), 99u);
    sht::Tracker tracker(params);
    const cv::Rect2d& g = seq.groundtruth[0];
    ASSERT_TRUE(tracker.init(cv::imread(seq.frames[0]),
                             cv::Rect2d(g.x - 1, g.y - 1, g.width, g.height)).ok);
    EXPECT_FALSE(tracker.learningPending());
    for (size_t f = 1; f < seq.frames.size(); ++f) {
      SCOPED_TRACE("threads " + std::to_string(threads) + ", frame " + std::to_string(f));
      const cv::Mat frame = cv::imread(seq.frames[f]);
      sht::TrackResult r = tracker.answer(frame);
      ASSERT_TRUE(r.ok) << r.error;
      EXPECT_TRUE(tracker.learningPending());
      // 1-based as track() stores them (the same + 1: x + 1 - 1 need not give back x's bits).
      EXPECT_EQ(cv::Rect2d(r.box.x + 1, r.box.y + 1, r.box.width, r.box.height),
                reference.boxes[f]);
      EXPECT_EQ(r.confidence, reference.confidences[f]);
      EXPECT_EQ(r.timings_ms.count("learn"), 0u);
      switch (f % 4) {
        case 0:  // learn() now, with its timings
          tracker.learn(&r);
          EXPECT_FALSE(tracker.learningPending());
          EXPECT_EQ(r.timings_ms.count("learn"), 1u);
          break;
        case 1:  // the const readers leave the updates pending
          EXPECT_TRUE(std::isfinite(tracker.confidenceAt(frame, r.state)));
          tracker.histogramTemplate();
          tracker.superpixelImage();
          EXPECT_TRUE(tracker.learningPending());
          break;
        case 2:  // the same parameters again: learnt first, nothing else changes
          ASSERT_TRUE(tracker.setParams(tracker.params()));
          EXPECT_FALSE(tracker.learningPending());
          break;
        default:  // left to the next answer()
          break;
      }
    }
  }
}

// threads is live, and a tracker moved mid-sequence goes on as it would have (the moved-from
// one is a fresh tracker, not tracking).
TEST(SequenceTracking, ThreadsChangedLiveAndMovedTrackerKeepTheBoxes) {
  const TrackRun reference = track(sht::Params(), 60);
  std::vector<sht::Sequence> seqs;
  std::string err;
  ASSERT_TRUE(sht::loadSequences(kBird2, "", &seqs, &err)) << err;
  const sht::Sequence& seq = seqs[0];
  sht::Tracker first{sht::Params()};
  const cv::Rect2d& g = seq.groundtruth[0];
  ASSERT_TRUE(first.init(cv::imread(seq.frames[0]), cv::Rect2d(g.x - 1, g.y - 1, g.width, g.height)).ok);
  sht::Tracker* tracker = &first;
  std::unique_ptr<sht::Tracker> moved;
  for (int f = 1; f < 60; ++f) {
    if (f == 20) {
      sht::Params p = tracker->params();
      p.threads = 2;
      ASSERT_TRUE(tracker->setParams(p));
      EXPECT_EQ(tracker->params().threads, 2);
    }
    if (f == 40) {
      moved = std::make_unique<sht::Tracker>(std::move(first));
      tracker = moved.get();
      EXPECT_FALSE(first.tracking());
      EXPECT_EQ(first.update(cv::imread(seq.frames[static_cast<size_t>(f)])).status,
                sht::TrackStatus::kNoTarget);
    }
    const sht::TrackResult r = tracker->update(cv::imread(seq.frames[static_cast<size_t>(f)]));
    ASSERT_TRUE(r.ok) << r.error;
    const cv::Rect2d box(r.box.x + 1, r.box.y + 1, r.box.width, r.box.height);
    EXPECT_EQ(box, reference.boxes[static_cast<size_t>(f)]) << "frame " << f;
    EXPECT_EQ(r.confidence, reference.confidences[static_cast<size_t>(f)]) << "frame " << f;
  }
}

// Mean-IoU floors on the whole bundled Bird2 (99 frames), default parameters (seed 1). The floor
// is the value measured at the commit that set it minus a margin for small, deliberate changes;
// a broken stage (a box that drifts off, a scale that collapses) falls far below it.
TEST(SequenceTracking, L2RlsAloneMeanIouFloor) {
  sht::Params params;  // the L2-RLS baseline's configuration, as the benchmark runs it
  std::string error;
  ASSERT_TRUE(sht::loadParamsYaml(std::string(SHT_CONFIG_DIR) + "/l2rls_only.yaml", &params, &error))
      << error;
  const TrackRun run = track(params);
  ASSERT_EQ(run.boxes.size(), 99u);
  // Measured 0.472 (sht_track --set use_global_search=false ... on test/data/sequences/Bird2;
  // 0.487 before the recovery particles).
  std::printf("L2-RLS alone, Bird2: mean IoU %.4f\n", run.scores.mean_iou);
  EXPECT_GE(run.scores.mean_iou, 0.40) << "measured 0.472 when the floor was set (0.487 before)";
}

TEST(SequenceTracking, FullShtMeanIouFloor) {
  const TrackRun run = track(sht::Params());
  ASSERT_EQ(run.boxes.size(), 99u);
  // Measured 0.564 at 6bb4542 with the colour merge (the default; 0.555 without it).
  std::printf("full SHT, Bird2: mean IoU %.4f\n", run.scores.mean_iou);
  EXPECT_GE(run.scores.mean_iou, 0.53) << "measured 0.564 when the floor was set";
}

TEST(SequenceTracking, ConfidenceIsInUnitInterval) {
  const TrackRun a = track(sht::Params(), 30);
  for (double c : a.confidences) {
    EXPECT_GE(c, 0.0);
    EXPECT_LE(c, 1.0);
  }
}

class TrackerInput : public ::testing::Test {
 protected:
  void SetUp() override {
    frame = cv::imread(kBird2 + "/img/0001.jpg");
    ASSERT_FALSE(frame.empty());
  }
  cv::Mat frame;
  const cv::Rect2d box{480, 175, 70, 70};
};

TEST_F(TrackerInput, UpdateBeforeInitReportsNoTarget) {
  sht::Tracker t;
  const sht::TrackResult r = t.update(frame);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, sht::TrackStatus::kNoTarget);
  EXPECT_NE(r.error.find("init"), std::string::npos);
}

TEST_F(TrackerInput, RejectsBadInitBoxes) {
  sht::Tracker t;
  const double nan = std::nan("");
  const cv::Rect2d bad[] = {{nan, 10, 20, 20}, {10, 10, 0, 20}, {10, 10, -5, 20},
                            {5000, 5000, 40, 40}, {-100, -100, 50, 50}, {0, 0, 1e6, 1e6}};
  for (const cv::Rect2d& b : bad) {
    const sht::TrackResult r = t.init(frame, b);
    EXPECT_FALSE(r.ok) << b;
    EXPECT_FALSE(r.error.empty());
    EXPECT_FALSE(t.tracking());
  }
  EXPECT_TRUE(t.init(frame, box).ok);
}

TEST_F(TrackerInput, RejectsBadImagesAndKeepsTracking) {
  sht::Tracker t;
  ASSERT_TRUE(t.init(frame, box).ok);
  const sht::AffineState before = t.state();
  const cv::Mat bad[] = {cv::Mat(), cv::Mat(frame.size(), CV_32FC3, cv::Scalar(0.5)),
                         cv::Mat(frame.size(), CV_8UC2, cv::Scalar(1, 2)), cv::Mat(4, 4, CV_8UC3)};
  for (const cv::Mat& m : bad) {
    const sht::TrackResult r = t.update(m);
    EXPECT_FALSE(r.ok);
    EXPECT_FALSE(r.error.empty());
    EXPECT_TRUE(t.tracking());
    EXPECT_EQ(t.state().cx, before.cx);
  }
  // Grey, BGRA and 16-bit frames of the right size are accepted.
  cv::Mat grey, bgra, deep;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(frame, bgra, cv::COLOR_BGR2BGRA);
  frame.convertTo(deep, CV_16UC3, 257.0);
  EXPECT_TRUE(t.update(grey).ok);
  EXPECT_TRUE(t.update(bgra).ok);
  EXPECT_TRUE(t.update(deep).ok);
}

TEST_F(TrackerInput, SizeChangeStopsTracking) {
  sht::Tracker t;
  ASSERT_TRUE(t.init(frame, box).ok);
  cv::Mat smaller;
  cv::resize(frame, smaller, cv::Size(360, 200));
  const sht::TrackResult r = t.update(smaller);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, sht::TrackStatus::kNoTarget);
  EXPECT_NE(r.error.find("720x400"), std::string::npos) << r.error;
  EXPECT_FALSE(t.tracking());
}

TEST_F(TrackerInput, GreyInitTracks) {
  cv::Mat grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  sht::Tracker t;
  ASSERT_TRUE(t.init(grey, box).ok);
  const sht::TrackResult r = t.update(grey);
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(r.state.cx, t.state().cx, 1e-9);
}

TEST_F(TrackerInput, BadParametersAreRefusedWithMessage) {
  sht::Tracker t;
  sht::Params p;
  p.num_particles = -3;
  std::string err;
  EXPECT_FALSE(t.setParams(p, &err));
  EXPECT_NE(err.find("num_particles = -3"), std::string::npos) << err;
  EXPECT_EQ(t.params().num_particles, 600);
}

TEST_F(TrackerInput, ReinitParametersWaitForInit) {
  sht::Tracker t;
  ASSERT_TRUE(t.init(frame, box).ok);
  sht::Params p;
  p.template_size = 24;
  p.num_particles = 200;
  ASSERT_TRUE(t.setParams(p));
  EXPECT_EQ(t.params().template_size, 32);  // needs a re-init
  EXPECT_EQ(t.params().num_particles, 200);  // applies live
  ASSERT_TRUE(t.init(frame, box).ok);
  EXPECT_EQ(t.params().template_size, 24);
}

// use_superpixel_matching is live: switched on after an init made without it, the next update
// runs the superpixel stage (its timing appears and the segmentation is there to display).
TEST_F(TrackerInput, SuperpixelMatchingSwitchedOnLiveRuns) {
  sht::Params off;
  off.use_superpixel_matching = false;
  sht::Tracker t(off);
  ASSERT_TRUE(t.init(frame, box).ok);
  sht::TrackResult r = t.update(frame);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.timings_ms.count("superpixel"), 0u);
  sht::Params on = off;
  on.use_superpixel_matching = true;
  ASSERT_TRUE(t.setParams(on));
  r = t.update(frame);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.timings_ms.count("superpixel"), 1u);
  EXPECT_FALSE(t.superpixelImage().empty());
}
