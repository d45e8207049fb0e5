// The integration mechanism of paper §IV (src/core/global_search.cpp): each of its three cases is
// reached by what the frame shows, with the default thresholds (the jump penalty off, as in the
// paper), on synthetic frames:
//   (i)   θ* > τ̄c, candidate accepted: the target jumps far beyond the local search unchanged;
//   (ii)  τc < θ* < τ̄c, local search at the candidate: it jumps again, with its look changed;
//   (iii) θ* < τc, local search at the last estimate: the target is gone.
// And the jump penalty (params.def, jump_penalty) keeps the estimate on a slightly changed
// target when a look-alike that fits a little better appears far from it, at the price of a far
// jump of the target itself with its look changed, which only a cap on the penalty follows.
// Last, the mirror hypothesis (params.def, use_mirror): a target that turns round (its mirror
// image) and moves out of the local search's reach is found again with it, and not without.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "metrics.hpp"
#include "params_io.hpp"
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

// Starts `tracker` on the target (first look) at `at` and lets the models learn it for `frames`
// frames in place; the last frame's result in *last. False if init failed.
bool learnTarget(sht::Tracker* tracker, const cv::Mat& bg, cv::Point at, int frames = 4,
                 sht::TrackResult* last = nullptr) {
  cv::Mat frame = bg.clone();
  drawTarget(&frame, at, 1.0);
  if (!tracker->init(frame, boxAt(at)).ok) return false;
  for (int f = 0; f < frames; ++f) {
    const sht::TrackResult r = tracker->update(frame);
    if (last) *last = r;
  }
  return true;
}

TEST(Integration, EachOfTheThreeCasesIsReachedByWhatTheFrameShows) {
  sht::Params params;  // the defaults: τc 0.165, τ̄c 0.8
  // The paper's integration: the jump penalty (the tests below) would hold the box back from
  // the 2.7-box-width jump of case (ii).
  params.jump_penalty = 0.0;
  sht::Tracker tracker(params);
  const cv::Mat bg = background();
  const cv::Point start(80, 110), first_jump(240, 140), second_jump(120, 160);

  sht::TrackResult still;
  ASSERT_TRUE(learnTarget(&tracker, bg, start, 4, &still));
  EXPECT_GT(sht::iou(still.box, boxAt(start)), 0.8) << "the target in place";

  // (i) 165 px away (about 20 σ of the particles' spread), the same look.
  cv::Mat frame = bg.clone();
  drawTarget(&frame, first_jump, 1.0);
  sht::TrackResult r = tracker.update(frame);
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("jump, same look: theta* %.3f, case %s, IoU %.3f\n", r.best_candidate_confidence,
              sht::toString(r.search_case), sht::iou(r.box, boxAt(first_jump)));
  EXPECT_EQ(r.search_case, sht::SearchCase::kAcceptCandidate);
  EXPECT_GT(r.best_candidate_confidence, params.tau_high);
  EXPECT_GT(sht::iou(r.box, boxAt(first_jump)), 0.6);

  // (ii) 130 px away, texture and colour half-way to grey.
  frame = bg.clone();
  drawTarget(&frame, second_jump, 0.6);
  r = tracker.update(frame);
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("jump, changed look: theta* %.3f, case %s, IoU %.3f\n", r.best_candidate_confidence,
              sht::toString(r.search_case), sht::iou(r.box, boxAt(second_jump)));
  EXPECT_EQ(r.search_case, sht::SearchCase::kLocalAtCandidate);
  EXPECT_GT(r.best_candidate_confidence, params.tau_low);
  EXPECT_LT(r.best_candidate_confidence, params.tau_high);
  EXPECT_GT(sht::iou(r.box, boxAt(second_jump)), 0.5);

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

// Where the box ends after one frame showing the target (look `target_look`) where it was and a
// look-alike (`other_look`) 1.5 box widths to its right, after a few frames of the target alone.
struct JumpRun {
  sht::TrackResult result;
  double iou_target = 0.0;
  double iou_other = 0.0;
};
JumpRun runLookalike(sht::Params params, double target_look, double other_look) {
  // The paper's 200×200 saliency frame, on which these cases were built: on the default 128² the
  // local search at the best candidate (θ* 0.77) ends on the target, with or without a penalty.
  params.saliency_size = 200;
  sht::Tracker tracker(params);
  const cv::Mat bg = background();
  const cv::Point at(100, 120), other(172, 120);
  JumpRun run;
  if (!learnTarget(&tracker, bg, at)) return run;
  cv::Mat frame = bg.clone();
  drawTarget(&frame, at, target_look);
  drawTarget(&frame, other, other_look);
  run.result = tracker.update(frame);
  run.iou_target = sht::iou(run.result.box, boxAt(at));
  run.iou_other = sht::iou(run.result.box, boxAt(other));
  std::printf("jump_penalty %.2f: theta* %.3f, case %s, IoU with the target %.3f, look-alike %.3f\n",
              params.jump_penalty, run.result.best_candidate_confidence,
              sht::toString(run.result.search_case), run.iou_target, run.iou_other);
  return run;
}

// The jump penalty decides the two cases below alone only without the translation filter; with
// it (the default) the filter's check of the candidates decides first (the last test here).
sht::Params withoutFilter() {
  sht::Params p;
  p.use_translation_filter = false;
  return p;
}

TEST(Integration, JumpPenaltyKeepsTheEstimateOnTheTargetAgainstAFarLookalike) {
  const double target_look = 0.76, other_look = 0.8;
  sht::Params off = withoutFilter();
  off.jump_penalty = 0.0;  // the paper: the look-alike's better fit moves the estimate
  const JumpRun jumped = runLookalike(off, target_look, other_look);
  ASSERT_TRUE(jumped.result.ok) << jumped.result.error;
  EXPECT_EQ(jumped.result.search_case, sht::SearchCase::kLocalAtCandidate);
  EXPECT_GT(jumped.iou_other, 0.6);

  const sht::Params penalty = withoutFilter();  // jump_penalty 0.5 beyond 0.3 box widths: 0.6 here
  const JumpRun kept = runLookalike(penalty, target_look, other_look);
  ASSERT_TRUE(kept.result.ok) << kept.result.error;
  EXPECT_EQ(kept.result.search_case, sht::SearchCase::kLocalAtCandidate);
  EXPECT_GT(kept.iou_target, 0.6);
}

// The target learnt for a few frames, then 165 px away (3.4 box widths) with its look changed
// (θ* about 0.6: case (ii)). Returns that frame's result.
sht::TrackResult farJumpWithChangedLook(const sht::Params& params, cv::Rect2d* truth) {
  sht::Tracker tracker(params);
  const cv::Mat bg = background();
  const cv::Point start(80, 110), jump(240, 140);
  sht::TrackResult r;
  if (!learnTarget(&tracker, bg, start)) {
    r.error = "init failed";
    return r;
  }
  cv::Mat frame = bg.clone();
  drawTarget(&frame, jump, 0.6);
  r = tracker.update(frame);
  *truth = boxAt(jump);
  std::printf("jump_max_distance %.1f: theta* %.3f, case %s, IoU %.3f\n", params.jump_max_distance,
              r.best_candidate_confidence, sht::toString(r.search_case), sht::iou(r.box, *truth));
  return r;
}

TEST(Integration, JumpPenaltyRefusesAFarJumpWithItsLookChangedUnlessCapped) {
  cv::Rect2d truth;
  const sht::Params penalty = withoutFilter();  // no cap: 0.5·(3.4 − 0.3) = 1.55, more than the better fit
  const sht::TrackResult refused = farJumpWithChangedLook(penalty, &truth);
  ASSERT_TRUE(refused.ok) << refused.error;
  EXPECT_EQ(refused.search_case, sht::SearchCase::kLocalAtCandidate);
  EXPECT_LT(sht::iou(refused.box, truth), 0.1);

  sht::Params capped = withoutFilter();
  capped.jump_max_distance = 1.0;  // at most 0.5·(1 − 0.3) = 0.35: the jump is followed
  const sht::TrackResult followed = farJumpWithChangedLook(capped, &truth);
  ASSERT_TRUE(followed.ok) << followed.error;
  EXPECT_EQ(followed.search_case, sht::SearchCase::kLocalAtCandidate);
  EXPECT_GT(sht::iou(followed.box, truth), 0.6);
}

// With the translation filter (the defaults) the candidate is checked against the window around
// the last estimate: the look-alike beside a target that is still there is refused whatever its
// fit, while a target that jumped away with its look changed, leaving nothing behind, is followed.
TEST(Integration, TranslationFilterRefusesALookalikeAndFollowsALoneJump) {
  const sht::Params defaults;
  ASSERT_TRUE(defaults.use_translation_filter);
  sht::Params no_penalty = defaults;
  no_penalty.jump_penalty = 0.0;  // the filter alone decides
  const JumpRun kept = runLookalike(no_penalty, 0.76, 0.8);
  ASSERT_TRUE(kept.result.ok) << kept.result.error;
  EXPECT_EQ(kept.result.search_case, sht::SearchCase::kLocalAtLast);
  EXPECT_GT(kept.iou_target, 0.6);

  cv::Rect2d truth;
  const sht::TrackResult followed = farJumpWithChangedLook(defaults, &truth);
  ASSERT_TRUE(followed.ok) << followed.error;
  EXPECT_EQ(followed.search_case, sht::SearchCase::kLocalAtCandidate);
  EXPECT_GT(sht::iou(followed.box, truth), 0.6);
}

// A target that is not its own mirror image: a brightness ramp from its left edge to its right
// and stripes on its left half only. `mirrored` draws it turned round (x → −x).
void drawAsymmetricTarget(cv::Mat* img, cv::Point c, bool mirrored) {
  for (int y = -kSide / 2; y < kSide / 2; ++y) {
    for (int x = -kSide / 2; x < kSide / 2; ++x) {
      const int u = mirrored ? -x - 1 : x;  // the column of the unturned target
      double v = 60.0 + 150.0 * (u + kSide / 2) / kSide;
      if (u < 0) v += 50.0 * std::cos(2 * M_PI * y / 12.0);
      cv::Vec3b& px = img->at<cv::Vec3b>(c.y + y, c.x + x);
      px = cv::Vec3b(cv::saturate_cast<uchar>(0.4 * v), cv::saturate_cast<uchar>(0.6 * v),
                     cv::saturate_cast<uchar>(v));
    }
  }
}

struct TurnRun {
  std::vector<sht::TrackResult> results;  // the frames after the turn
  std::vector<double> iou;
};
// The L2-RLS + global search configuration of issue 3 (config/global_search_only.yaml, which
// switches use_mirror on), with use_mirror as given: the target learnt for 5 frames at `start`,
// then turned round 1.2 box widths away (7 σ of the particles' spread: out of the local
// search's reach, and near enough for the jump penalty to let a good fit pass) for 4 frames,
// then turned back where it is.
TurnRun runTurn(bool use_mirror) {
  sht::Params params;
  std::string error;
  EXPECT_TRUE(sht::loadParamsYaml(std::string(SHT_CONFIG_DIR) + "/global_search_only.yaml",
                                  &params, &error))
      << error;
  params.use_mirror = use_mirror;
  sht::Tracker tracker(params);
  const cv::Mat bg = background();
  const cv::Point start(90, 110), turned(148, 120);
  cv::Mat frame = bg.clone();
  drawAsymmetricTarget(&frame, start, false);
  EXPECT_TRUE(tracker.init(frame, boxAt(start)).ok);
  for (int f = 0; f < 5; ++f) tracker.update(frame);
  TurnRun run;
  for (int f = 0; f < 5; ++f) {
    frame = bg.clone();
    drawAsymmetricTarget(&frame, turned, f < 4);  // the last frame: turned back
    run.results.push_back(tracker.update(frame));
    run.iou.push_back(sht::iou(run.results.back().box, boxAt(turned)));
    std::printf("use_mirror %d, frame %d (%s): theta* %.3f, case %s, mirrored %d, IoU %.3f\n",
                use_mirror ? 1 : 0, f, f < 4 ? "turned" : "turned back",
                run.results.back().best_candidate_confidence,
                sht::toString(run.results.back().search_case),
                run.results.back().mirrored ? 1 : 0, run.iou.back());
  }
  return run;
}

TEST(Integration, MirrorHypothesisFindsATargetThatTurnedRound) {
  const TurnRun with = runTurn(true);
  // Found at once, turned, and followed with the model's orientation mirrored.
  for (int f = 0; f < 4; ++f) {
    EXPECT_TRUE(with.results[static_cast<size_t>(f)].mirrored) << "frame " << f;
    EXPECT_GT(with.iou[static_cast<size_t>(f)], 0.7) << "frame " << f;
  }
  // Turned back: the unflipped view wins again and the orientation returns.
  EXPECT_FALSE(with.results[4].mirrored);
  EXPECT_GT(with.iou[4], 0.7);

  // Without it the turned target is not recognised: the box does not reach it.
  const TurnRun without = runTurn(false);
  for (int f = 0; f < 4; ++f) {
    EXPECT_FALSE(without.results[static_cast<size_t>(f)].mirrored);
    EXPECT_LT(without.iou[static_cast<size_t>(f)], 0.3) << "frame " << f;
  }
}

}  // namespace
