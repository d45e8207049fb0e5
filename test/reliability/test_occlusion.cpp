// Fault behaviour of the default Tracker on real frames (docs/RELIABILITY.md, "Node faults"):
//   - full occlusion: test/data/sequences/Jogging_occlusion (OTB Jogging-1, frames 51-110; the
//     pole hides the runner completely on excerpt frames 21-25, original 71-75);
//   - the target leaving the frame: the same real frames seen through a moving 200x288 crop
//     window, so that the runner leaves the crop on the left and comes back.
// The reported status must leave kTracking while the target is hidden or outside (rather than
// following the background with full confidence), and the IoU with the ground truth must recover
// once the target is visible again.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "metrics.hpp"
#include "params_io.hpp"
#include "sequence.hpp"
#include "sht_tracker/tracker.hpp"

namespace {

// Floors: measured value minus a margin. Measured with the default Params (seed 1; the history
// of these figures is in docs/RELIABILITY.md):
//   occlusion: frames 21-25 not 'tracking' 5/5; mean IoU frames 31-60 0.822 (2-18: 0.755);
//   exit: frames 11-18 (outside) not 'tracking' 8/8; mean IoU 25-31 0.656 (at 6bb4542).
// L2-RLS alone (no global search, superpixels or refinement): mean IoU frames 31-60 0.810 with
// the recovery particles, 0.000 without (recovery_share 0: the track stays on the pole's sign).
constexpr double kOcclusionAfterFloor = 0.60;  // set at 0.830 - 0.230
constexpr double kExitBackFloor = 0.55;        // set at 0.724 - 0.174
constexpr double kL2RlsAfterFloor = 0.65;  // 0.810 - 0.160

const std::string kJogging = std::string(SHT_TEST_DATA) + "/sequences/Jogging_occlusion";

struct Frame {
  cv::Mat image;
  cv::Rect2d truth;  // 0-based; width 0: the target is outside the image
};

struct Record {
  sht::TrackStatus status = sht::TrackStatus::kNoTarget;
  double confidence = 0.0;
  double occlusion_ratio = 0.0;
  double iou = 0.0;
  bool recovery = false;
};

const char* statusName(sht::TrackStatus s) {
  switch (s) {
    case sht::TrackStatus::kTracking:
      return "tracking";
    case sht::TrackStatus::kLowConfidence:
      return "low_confidence";
    case sht::TrackStatus::kLost:
      return "lost";
    default:
      return "no_target";
  }
}

std::vector<Frame> loadJogging() {
  std::vector<sht::Sequence> seqs;
  std::string err;
  EXPECT_TRUE(sht::loadSequences(kJogging, "", &seqs, &err)) << err;
  std::vector<Frame> frames;
  if (seqs.empty()) return frames;
  const sht::Sequence& seq = seqs[0];
  EXPECT_EQ(seq.frames.size(), 60u);
  EXPECT_EQ(seq.groundtruth.size(), seq.frames.size());
  for (size_t i = 0; i < seq.frames.size() && i < seq.groundtruth.size(); ++i) {
    const cv::Rect2d& g = seq.groundtruth[i];
    frames.push_back({cv::imread(seq.frames[i]), cv::Rect2d(g.x - 1, g.y - 1, g.width, g.height)});
    EXPECT_FALSE(frames.back().image.empty()) << seq.frames[i];
  }
  return frames;
}

// Runs the default tracker from frames[0] (init on its ground truth); one record per frame and
// a printed table (frame, status, confidence, occlusion ratio, IoU) for the report.
std::vector<Record> run(const std::vector<Frame>& frames, const char* label,
                        const sht::Params& params = sht::Params()) {
  sht::Tracker tracker(params);
  std::vector<Record> out;
  for (size_t i = 0; i < frames.size(); ++i) {
    const sht::TrackResult r =
        i == 0 ? tracker.init(frames[i].image, frames[i].truth) : tracker.update(frames[i].image);
    EXPECT_TRUE(r.ok) << "frame " << i + 1 << ": " << r.error;
    Record rec;
    rec.status = r.status;
    rec.confidence = r.confidence;
    rec.occlusion_ratio = r.occlusion_ratio;
    rec.recovery = r.recovery_search;
    rec.iou = frames[i].truth.width > 0 ? sht::iou(r.box, frames[i].truth) : std::nan("");
    out.push_back(rec);
    std::printf("%s frame %2zu status %-14s confidence %.3f occlusion %.3f iou %.3f\n", label,
                i + 1, statusName(rec.status), rec.confidence, rec.occlusion_ratio, rec.iou);
  }
  return out;
}

// Frames [first, last] (1-based, inclusive) whose status is not kTracking.
int notTracking(const std::vector<Record>& recs, int first, int last) {
  int n = 0;
  for (int f = first; f <= last; ++f)
    if (recs[size_t(f - 1)].status != sht::TrackStatus::kTracking) ++n;
  return n;
}

double meanIou(const std::vector<Record>& recs, int first, int last) {
  double sum = 0.0;
  for (int f = first; f <= last; ++f) sum += recs[size_t(f - 1)].iou;
  return sum / (last - first + 1);
}

}  // namespace

// Excerpt frames 21-25 (original 71-75): the runner is entirely behind the pole (checked by eye
// on the frames; the OTB box stays on the pole). She is fully visible again from frame 30 (80).
TEST(Occlusion, StatusLeavesTrackingBehindThePoleAndIouRecovers) {
  const std::vector<Frame> frames = loadJogging();
  ASSERT_EQ(frames.size(), 60u);
  const std::vector<Record> recs = run(frames, "occlusion");
  const double before = meanIou(recs, 2, 18);
  const double after = meanIou(recs, 31, 60);
  const int hidden = notTracking(recs, 21, 25);
  std::printf("occlusion: mean IoU frames 2-18 %.3f, 31-60 %.3f; frames 21-25 not 'tracking': %d/5\n",
              before, after, hidden);
  // Behind the pole the estimate must be reported as doubtful (measured 5/5; one frame margin).
  EXPECT_GE(hidden, 4) << "the status stayed 'tracking' on the pole";
  // After the target reappears the track must be back on it.
  EXPECT_GE(after, kOcclusionAfterFloor);
}

// The runner (left edge x 80-130 on excerpt frames 30-60, 21-31 px wide) seen through a 180-px-wide
// window whose left edge moves 0 -> 170 px in steps of 30 (she leaves on the left), stays 7 frames
// at 170 (she is entirely outside), and comes back. Frames 30-60 of the excerpt, so she is never occluded by the pole meanwhile.
TEST(Occlusion, TargetLeavingTheFrameIsNotTrackedOnTheBackgroundAndIsFoundAgain) {
  const std::vector<Frame> all = loadJogging();
  ASSERT_EQ(all.size(), 60u);
  // Crop offsets, one per frame: 6 still, 6 moving out, 6 outside, 6 moving back, 7 still.
  const std::vector<int> offsets = {0,   0,   0,   0,   0,   0,   30,  60,  90,  120, 150,
                                    170, 170, 170, 170, 170, 170, 170, 150, 120, 90,  60,
                                    30,  0,   0,   0,   0,   0,   0,   0,   0};
  ASSERT_EQ(offsets.size(), 31u);
  constexpr int kWindow = 180;  // 170 + 180 <= 352, the frame width
  std::vector<Frame> frames;
  for (size_t k = 0; k < offsets.size(); ++k) {
    const Frame& src = all[29 + k];
    const cv::Rect window(offsets[k], 0, kWindow, src.image.rows);
    Frame f;
    f.image = src.image(window).clone();
    const cv::Rect2d shifted(src.truth.x - offsets[k], src.truth.y, src.truth.width,
                             src.truth.height);
    const cv::Rect2d visible = shifted & cv::Rect2d(0, 0, kWindow, src.image.rows);
    // Ground truth only where at least half of the target is inside the window.
    f.truth = visible.area() >= 0.5 * shifted.area() ? shifted : cv::Rect2d();
    frames.push_back(f);
  }
  const std::vector<Record> recs = run(frames, "exit");
  int outside_first = 0, outside_last = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    const double right = all[29 + k].truth.x + all[29 + k].truth.width;
    if (right <= offsets[k]) {  // entirely outside the window
      if (!outside_first) outside_first = int(k) + 1;
      outside_last = int(k) + 1;
    }
  }
  ASSERT_GT(outside_first, 0);
  const int outside = outside_last - outside_first + 1;
  const int doubtful = notTracking(recs, outside_first, outside_last);
  const double back = meanIou(recs, 25, 31);
  std::printf("exit: target outside on frames %d-%d; not 'tracking' there: %d/%d; mean IoU frames "
              "25-31 (back, window still) %.3f\n",
              outside_first, outside_last, doubtful, outside, back);
  EXPECT_GE(doubtful, outside - 1) /* measured 8/8 */ << "the status stayed 'tracking' with the target outside";
  EXPECT_GE(back, kExitBackFloor);
}

// L2-RLS alone has no global search to re-find the runner: behind the pole the estimate slides
// onto the dark sign on the pole, which the camera pan carries away from her. The recovery
// particles (Params::recovery_share, drawn around the last confident estimate while the status
// is not 'tracking') must bring the track back once she reappears next to the pole.
TEST(Occlusion, L2RlsAloneReacquiresTheRunnerAfterThePoleWithRecoveryParticles) {
  const std::vector<Frame> frames = loadJogging();
  ASSERT_EQ(frames.size(), 60u);
  sht::Params p;  // the L2-RLS baseline's configuration, as the benchmark runs it
  std::string error;
  ASSERT_TRUE(sht::loadParamsYaml(std::string(SHT_CONFIG_DIR) + "/l2rls_only.yaml", &p, &error))
      << error;
  ASSERT_GT(p.recovery_share, 0.0);
  const std::vector<Record> with = run(frames, "l2rls", p);
  p.recovery_share = 0.0;
  const std::vector<Record> without = run(frames, "l2rls-no-recovery", p);
  const double after_with = meanIou(with, 31, 60);
  const double after_without = meanIou(without, 31, 60);
  std::printf("L2-RLS alone: mean IoU frames 31-60 %.3f with recovery particles, %.3f without\n",
              after_with, after_without);
  EXPECT_GE(notTracking(with, 21, 25), 4) << "the status stayed 'tracking' on the pole";
  EXPECT_GE(after_with, kL2RlsAfterFloor);
  // The result says when the recovery particles ran: on every frame after an unconfident one
  // (while within recovery_frames of the last confident estimate), never with recovery_share 0.
  for (size_t i = 1; i < with.size(); ++i) {
    const bool expected = with[i - 1].status != sht::TrackStatus::kTracking;
    EXPECT_EQ(with[i].recovery, expected) << "frame " << i + 1;
    EXPECT_FALSE(without[i].recovery) << "frame " << i + 1;
  }
}
