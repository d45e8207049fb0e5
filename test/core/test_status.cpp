// The reported status with the translation filter (params.def, status_low_psr): it follows the
// peak-to-sidelobe ratio of the filter's own response (before the colour merge), never changes
// the boxes, and says low confidence while the target is replaced by something else.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sequence.hpp"
#include "sht_tracker/tracker.hpp"

namespace {

const std::string kBird2 = std::string(SHT_TEST_DATA) + "/sequences/Bird2";

struct StatusRun {
  std::vector<sht::TrackResult> results;
};

// The first n frames of Bird2 from its first ground-truth box; from frame `blank_from` on (if
// >= 0) each frame is replaced by a uniform grey image of the same size.
StatusRun track(const sht::Params& p, int n, int blank_from = -1) {
  std::vector<sht::Sequence> seqs;
  std::string err;
  EXPECT_TRUE(sht::loadSequences(kBird2, "", &seqs, &err)) << err;
  StatusRun run;
  if (seqs.empty()) return run;
  const sht::Sequence& seq = seqs[0];
  sht::Tracker t(p);
  for (int k = 0; k < n && k < static_cast<int>(seq.frames.size()); ++k) {
    cv::Mat frame = cv::imread(seq.frames[static_cast<size_t>(k)]);
    if (blank_from >= 0 && k >= blank_from) frame = cv::Mat(frame.size(), CV_8UC3, cv::Scalar::all(128));
    if (k == 0) {
      const cv::Rect2d& g = seq.groundtruth[0];
      run.results.push_back(t.init(frame, cv::Rect2d(g.x - 1, g.y - 1, g.width, g.height)));
    } else {
      run.results.push_back(t.update(frame));
    }
  }
  return run;
}

}  // namespace

// status_low_psr decides the reported status from the PSR alone (with the confidence above
// lost_threshold), and changing it leaves every box as it was.
TEST(Status, FollowsThePsrAndNeverMovesTheBox) {
  sht::Params p;
  p.use_translation_filter = true;  // the default; said here because the test is about it
  const int n = 20;
  const StatusRun base = track(p, n);
  sht::Params strict = p;
  strict.status_low_psr = 1e3;  // no PSR reaches it
  const StatusRun never = track(strict, n);
  sht::Params lax = p;
  lax.status_low_psr = 0.0;
  const StatusRun always = track(lax, n);
  ASSERT_EQ(base.results.size(), static_cast<size_t>(n));
  ASSERT_EQ(never.results.size(), base.results.size());
  ASSERT_EQ(always.results.size(), base.results.size());
  int tracking = 0;
  for (size_t k = 1; k < base.results.size(); ++k) {
    const sht::TrackResult& r = base.results[k];
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_GT(r.translation_psr, 0.0) << "frame " << k + 1;
    EXPECT_GT(r.filter_psr, 0.0) << "frame " << k + 1;
    const sht::TrackStatus expected =
        r.confidence < p.lost_threshold ? sht::TrackStatus::kLost
        : r.filter_psr < p.status_low_psr ? sht::TrackStatus::kLowConfidence
                                          : sht::TrackStatus::kTracking;
    EXPECT_EQ(r.status, expected) << "frame " << k + 1 << " filter psr " << r.filter_psr;
    tracking += r.status == sht::TrackStatus::kTracking;
    for (const StatusRun* other : {&never, &always}) {
      const sht::TrackResult& o = other->results[k];
      EXPECT_EQ(o.box, r.box) << "frame " << k + 1;
      EXPECT_EQ(o.confidence, r.confidence) << "frame " << k + 1;
    }
    EXPECT_NE(never.results[k].status, sht::TrackStatus::kTracking) << "frame " << k + 1;
    if (r.confidence >= p.lost_threshold) {
      EXPECT_EQ(always.results[k].status, sht::TrackStatus::kTracking) << "frame " << k + 1;
    }
  }
  // Bird2's first frames are tracked well (the tracker's IoU there is above 0.6): most of them
  // must be reported tracking at the default threshold.
  EXPECT_GT(tracking, n / 2) << "of " << n - 1 << " frames";
}

// With the colour merge (on by default) the status reads the filter's own PSR, which is the
// merged response's PSR when the merge is off; the merge never touches the filter's own PSR on
// the first frame after init (the same filter, the same window).
TEST(Status, ReadsTheFilterPsrBeforeTheColourMerge) {
  sht::Params merged;
  merged.use_translation_filter = true;
  merged.translation_filter_colour_weight = 0.1;
  sht::Params alone = merged;
  alone.translation_filter_colour_weight = 0.0;
  const int n = 12;
  const StatusRun with = track(merged, n);
  const StatusRun without = track(alone, n);
  ASSERT_EQ(with.results.size(), static_cast<size_t>(n));
  ASSERT_EQ(without.results.size(), static_cast<size_t>(n));
  EXPECT_EQ(with.results[1].filter_psr, without.results[1].filter_psr);
  int merged_lower = 0;
  for (size_t k = 1; k < with.results.size(); ++k) {
    const sht::TrackResult& r = with.results[k];
    const sht::TrackResult& o = without.results[k];
    EXPECT_EQ(o.filter_psr, o.translation_psr) << "frame " << k + 1;
    EXPECT_NE(r.filter_psr, r.translation_psr) << "frame " << k + 1;
    merged_lower += r.translation_psr < r.filter_psr;
  }
  // The colour term widens the peak: the merged map's PSR is the lower one on most frames.
  EXPECT_GT(merged_lower, (n - 1) / 2) << "of " << n - 1 << " frames";
}

// A target that vanishes (the frame turns uniform grey) gives no clear peak: the status must
// not stay tracking.
TEST(Status, NotTrackingWhenTheTargetVanishes) {
  sht::Params p;
  p.use_translation_filter = true;
  const int n = 16, blank_from = 10;
  const StatusRun run = track(p, n, blank_from);
  ASSERT_EQ(run.results.size(), static_cast<size_t>(n));
  for (int k = blank_from; k < n; ++k) {
    const sht::TrackResult& r = run.results[static_cast<size_t>(k)];
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_NE(r.status, sht::TrackStatus::kTracking)
        << "frame " << k + 1 << ": filter psr " << r.filter_psr << ", confidence " << r.confidence;
  }
}

// Without the translation filter the reported status is the confidence's, as before.
TEST(Status, ConfidenceAloneWithoutTheFilter) {
  sht::Params p;
  p.use_translation_filter = false;
  const StatusRun run = track(p, 12);
  for (size_t k = 1; k < run.results.size(); ++k) {
    const sht::TrackResult& r = run.results[k];
    EXPECT_EQ(r.translation_psr, 0.0);
    EXPECT_EQ(r.filter_psr, 0.0);
    const sht::TrackStatus expected =
        r.confidence < p.lost_threshold            ? sht::TrackStatus::kLost
        : r.confidence < p.low_confidence_threshold ? sht::TrackStatus::kLowConfidence
                                                    : sht::TrackStatus::kTracking;
    EXPECT_EQ(r.status, expected) << "frame " << k + 1;
  }
}
