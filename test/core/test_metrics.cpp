// Scoring (metrics.hpp) against hand-computed values (overlap and reported status), the
// ground-truth parser on every delimiter/line-ending variant the OTB files use, and OTB folder
// loading incl. Jogging's layout.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "metrics.hpp"
#include "sequence.hpp"

namespace fs = std::filesystem;

namespace {

// Three frames, worked out by hand (10x10 boxes, OTB 1-based):
//   frame 1: track = truth                          IoU 1,   centre error 0
//   frame 2: track shifted 5 px right of truth      overlap 5x10 = 50, union 150: IoU 1/3, CE 5
//   frame 3: track 30 px right and 40 px down       IoU 0,   CE hypot(30, 40) = 50
const std::vector<cv::Rect2d> kTruth = {{1, 1, 10, 10}, {11, 1, 10, 10}, {1, 1, 10, 10}};
const std::vector<cv::Rect2d> kTrack = {{1, 1, 10, 10}, {16, 1, 10, 10}, {31, 41, 10, 10}};

}  // namespace

TEST(Metrics, IouAndCentreErrorOfSingleBoxes) {
  EXPECT_DOUBLE_EQ(sht::iou(kTrack[0], kTruth[0]), 1.0);
  EXPECT_DOUBLE_EQ(sht::iou(kTrack[1], kTruth[1]), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(sht::iou(kTrack[2], kTruth[2]), 0.0);
  EXPECT_DOUBLE_EQ(sht::centreError(kTrack[1], kTruth[1]), 5.0);
  EXPECT_DOUBLE_EQ(sht::centreError(kTrack[2], kTruth[2]), 50.0);
  // Different sizes: centres (1 + 9/2, 1 + 9/2) = (5.5, 5.5) and (1 + 19/2, 1 + 3/2) = (10.5, 2.5).
  EXPECT_DOUBLE_EQ(sht::centreError({1, 1, 10, 10}, {1, 1, 20, 4}), std::hypot(5.0, 3.0));
  // Contained box: 4x4 inside 10x10 → 16 / 100.
  EXPECT_DOUBLE_EQ(sht::iou({3, 3, 4, 4}, {1, 1, 10, 10}), 0.16);
  // No area or NaN: IoU 0.
  EXPECT_DOUBLE_EQ(sht::iou({1, 1, 0, 10}, {1, 1, 10, 10}), 0.0);
  EXPECT_DOUBLE_EQ(sht::iou({std::nan(""), 1, 10, 10}, {1, 1, 10, 10}), 0.0);
}

TEST(Metrics, ThreeFrameExampleMatchesHandComputedScores) {
  const sht::Scores s = sht::scoreTrack(kTrack, kTruth);
  EXPECT_EQ(s.frames, 3);
  EXPECT_EQ(s.missing, 0);
  EXPECT_NEAR(s.mean_iou, (1.0 + 1.0 / 3.0 + 0.0) / 3.0, 1e-12);  // 4/9
  // Success: IoU > t. t = 0 .. 0.30 (7 thresholds): frames 1, 2 → 2/3; t = 0.35 .. 0.95
  // (13 thresholds): frame 1 → 1/3; t = 1: none. AUC = (7·2/3 + 13·1/3) / 21 = 9/21 = 3/7.
  ASSERT_EQ(s.success.size(), 21u);
  for (int t = 0; t <= 6; ++t) EXPECT_NEAR(s.success[size_t(t)], 2.0 / 3.0, 1e-12) << t;
  for (int t = 7; t <= 19; ++t) EXPECT_NEAR(s.success[size_t(t)], 1.0 / 3.0, 1e-12) << t;
  EXPECT_DOUBLE_EQ(s.success[20], 0.0);
  EXPECT_NEAR(s.auc, 3.0 / 7.0, 1e-12);
  // Precision: CE ≤ t px. t = 0..4: 1/3; 5..49: 2/3; 50: 1.
  ASSERT_EQ(s.precision.size(), 51u);
  EXPECT_NEAR(s.precision[4], 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.precision[5], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.precision[49], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.precision[50], 1.0, 1e-12);
  EXPECT_NEAR(s.precision20, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.mean_centre_error, 55.0 / 3.0, 1e-12);
  ASSERT_EQ(s.frame_iou.size(), 3u);
  EXPECT_NEAR(s.frame_iou[1], 1.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.frame_centre_error[2], 50.0);
}

TEST(Metrics, InvalidTruthIsSkippedAndMissingBoxFailsEveryThreshold) {
  std::vector<cv::Rect2d> truth = kTruth, track = kTrack;
  truth.push_back({std::nan(""), 0, 0, 0});  // frame 4: target absent → not scored
  track.push_back({1, 1, 10, 10});
  truth.push_back({1, 1, 10, 10});  // frame 5: tracker gave no box
  track.push_back({0, 0, 0, 0});
  const sht::Scores s = sht::scoreTrack(track, truth, cv::Size(30, 40));
  EXPECT_EQ(s.frames, 4);
  EXPECT_EQ(s.missing, 1);
  EXPECT_TRUE(std::isnan(s.frame_iou[3]));
  EXPECT_NEAR(s.mean_iou, (4.0 / 3.0) / 4.0, 1e-12);
  EXPECT_NEAR(s.precision[50], 3.0 / 4.0, 1e-12);  // the missing box fails even 50 px
  EXPECT_NEAR(s.success[0], 2.0 / 4.0, 1e-12);
  // Missing box charged the frame diagonal hypot(30, 40) = 50.
  EXPECT_NEAR(s.mean_centre_error, (0.0 + 5.0 + 50.0 + 50.0) / 4.0, 1e-12);
  // Without a frame size: the extent of the valid truth boxes, (21, 11) → hypot(21, 11).
  const sht::Scores u = sht::scoreTrack(track, truth);
  EXPECT_NEAR(u.mean_centre_error, (55.0 + std::hypot(21.0, 11.0)) / 4.0, 1e-12);
}

TEST(Metrics, ScoresOnlyTheCommonLengthAndEmptyInputIsZero) {
  const std::vector<cv::Rect2d> short_track(kTrack.begin(), kTrack.begin() + 2);
  const sht::Scores s = sht::scoreTrack(short_track, kTruth);
  EXPECT_EQ(s.frames, 2);
  EXPECT_NEAR(s.mean_iou, 2.0 / 3.0, 1e-12);
  const sht::Scores e = sht::scoreTrack({}, kTruth);
  EXPECT_EQ(e.frames, 0);
  EXPECT_DOUBLE_EQ(e.auc, 0.0);
  EXPECT_EQ(e.success.size(), 21u);
  EXPECT_EQ(e.precision.size(), 51u);
}

TEST(Metrics, AverageScoresAveragesCurvesPerSequence) {
  const sht::Scores a = sht::scoreTrack(kTrack, kTruth);  // AUC 3/7
  const sht::Scores b = sht::scoreTrack(kTruth, kTruth);  // perfect: success 1 except t = 1
  const sht::Scores m = sht::averageScores({a, b});
  EXPECT_EQ(m.frames, 6);
  EXPECT_NEAR(m.auc, (3.0 / 7.0 + 20.0 / 21.0) / 2.0, 1e-12);
  EXPECT_NEAR(m.success[7], (1.0 / 3.0 + 1.0) / 2.0, 1e-12);
  EXPECT_NEAR(m.precision20, (2.0 / 3.0 + 1.0) / 2.0, 1e-12);
  EXPECT_NEAR(m.mean_centre_error, (55.0 / 3.0) / 2.0, 1e-12);
  // The mean curve's AUC equals the mean AUC (AUC is linear in the curve).
  double auc = 0.0;
  for (double v : m.success) auc += v / 21.0;
  EXPECT_NEAR(auc, m.auc, 1e-12);
  EXPECT_DOUBLE_EQ(sht::averageScores({}).auc, 0.0);
}

TEST(Metrics, SizeRatioAndIouAtTheTrueSizeSeparatePositionFromSize) {
  // Frame 1: twice the truth's side, same centre (5.5, 5.5): IoU 100/400, position perfect.
  // Frame 2: the truth's size, 5 px to the right: IoU 1/3 both ways, size ratio 1.
  // Frame 3: half the truth's side, same centre (10.5, 10.5): IoU 100/400, position perfect.
  const std::vector<cv::Rect2d> truth = {{1, 1, 10, 10}, {11, 1, 10, 10}, {1, 1, 20, 20}};
  const std::vector<cv::Rect2d> track = {{-4, -4, 20, 20}, {16, 1, 10, 10}, {6, 6, 10, 10}};
  const sht::Scores s = sht::scoreTrack(track, truth);
  EXPECT_NEAR(s.mean_iou, (0.25 + 1.0 / 3.0 + 0.25) / 3.0, 1e-12);
  EXPECT_NEAR(s.iou_true_size, (1.0 + 1.0 / 3.0 + 1.0) / 3.0, 1e-12);
  EXPECT_NEAR(s.size_ratio, 1.0, 1e-12);  // geometric mean of 2, 1 and 0.5
  // Only frame 1: too large by 2. A frame without a box costs iou_true_size but not the ratio.
  std::vector<cv::Rect2d> one_track = {track[0], {0, 0, 0, 0}};
  const std::vector<cv::Rect2d> one_truth = {truth[0], truth[1]};
  const sht::Scores big = sht::scoreTrack(one_track, one_truth);
  EXPECT_NEAR(big.size_ratio, 2.0, 1e-12);
  EXPECT_NEAR(big.iou_true_size, 0.5, 1e-12);
  // No box at all: ratio undefined.
  EXPECT_TRUE(std::isnan(sht::scoreTrack({{0, 0, 0, 0}}, {truth[0]}).size_ratio));
  // Across sequences: geometric mean of the ratios (2 and 8 → 4), NaN ones left out.
  sht::Scores a, b, c;
  a.size_ratio = 2.0;
  b.size_ratio = 8.0;
  a.iou_true_size = 0.2;
  b.iou_true_size = 0.6;
  const sht::Scores m = sht::averageScores({a, b, c});
  EXPECT_NEAR(m.size_ratio, 4.0, 1e-12);
  EXPECT_NEAR(m.iou_true_size, 0.8 / 3.0, 1e-12);
  EXPECT_TRUE(std::isnan(sht::averageScores({c}).size_ratio));
}

// ---- reported status against the overlap ------------------------------------------------------

// Ten frames, worked out by hand (IoU, reported tracking):
//   0: 1.0,  no   init frame: never counted (it would be a missed frame)
//   1: 0.05, yes  false tracking           6: 0.09, yes  false tracking
//   2: 0.8,  yes  overlapping, kept        7: 0.5,  no   overlapping (0.5 counts), missed
//   3: 0.6,  no   overlapping, missed      8: 0.1,  yes  tracking, not false (0.1 is not < 0.1)
//   4: 0.3,  no   neither                  9: 0.2,  no   neither
//   5: NaN,  yes  truth not scored: skipped
// Tracking frames 1, 2, 6, 8: false tracking 2 / 4. Frames with IoU >= 0.5: 2, 3, 7: missed
// 2 / 3. The swapped readings give other values: of the frames with IoU < 0.1 (1, 6) the share
// reported tracking is 1; of the frames reported not tracking (3, 4, 7, 9) the share with
// IoU >= 0.5 is 2 / 4.
TEST(Metrics, StatusSharesFollowTheirDefinitions) {
  const double nan = std::nan("");
  const std::vector<double> iou = {1.0, 0.05, 0.8, 0.6, 0.3, nan, 0.09, 0.5, 0.1, 0.2};
  const std::vector<char> tracking = {0, 1, 1, 0, 0, 1, 1, 0, 1, 0};
  const sht::StatusScores s = sht::scoreStatus(iou, tracking);
  EXPECT_EQ(s.frames, 8);
  EXPECT_EQ(s.tracking, 4);
  EXPECT_EQ(s.false_tracking, 2);
  EXPECT_EQ(s.overlapping, 3);
  EXPECT_EQ(s.missed, 2);
  EXPECT_DOUBLE_EQ(s.falseTrackingShare(), 0.5);
  EXPECT_DOUBLE_EQ(s.missedShare(), 2.0 / 3.0);
  // Only the common length counts; nothing reported tracking or no overlap: undefined.
  const sht::StatusScores two = sht::scoreStatus(iou, {0, 0});
  EXPECT_EQ(two.frames, 1);
  EXPECT_EQ(two.missed, 0);
  EXPECT_TRUE(std::isnan(two.falseTrackingShare()));
  EXPECT_TRUE(std::isnan(two.missedShare()));
  EXPECT_EQ(sht::scoreStatus({1.0}, {1}).frames, 0);  // the init frame alone
}

TEST(Metrics, StatusSharesArePooledOverFrames) {
  // Sequence a: false tracking 2 / 4, missed 2 / 3 (above). Sequence b: frame 1 tracked with
  // IoU 0 (false: 1 / 1), frame 2 at IoU 0.9 reported not tracking (missed 1 / 1).
  const double nan = std::nan("");
  const sht::StatusScores a = sht::scoreStatus(
      {1.0, 0.05, 0.8, 0.6, 0.3, nan, 0.09, 0.5, 0.1, 0.2}, {0, 1, 1, 0, 0, 1, 1, 0, 1, 0});
  const sht::StatusScores b = sht::scoreStatus({1.0, 0.0, 0.9}, {1, 1, 0});
  const sht::StatusScores m = sht::sumStatus({a, b});
  EXPECT_EQ(m.frames, 10);
  // Pooled: 3 / 5 and 3 / 4 (the mean of the per-sequence shares would be 0.75 and 5 / 6).
  EXPECT_DOUBLE_EQ(m.falseTrackingShare(), 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(m.missedShare(), 3.0 / 4.0);
  EXPECT_EQ(sht::sumStatus({}).frames, 0);
}

// ---- ground-truth parser ----------------------------------------------------------------------

namespace {
void expectTwoBoxes(const std::string& text) {
  const std::vector<cv::Rect2d> b = sht::parseGroundTruth(text);
  ASSERT_EQ(b.size(), 2u) << "text: '" << text << "'";
  EXPECT_EQ(b[0], cv::Rect2d(82, 218, 69, 73)) << text;
  EXPECT_EQ(b[1], cv::Rect2d(86.5, 216, 69, 73.25)) << text;
}
}  // namespace

TEST(GroundTruthParser, AcceptsEveryDelimiterAndLineEnding) {
  expectTwoBoxes("82,218,69,73\n86.5,216,69,73.25\n");            // comma, LF (Bird2)
  expectTwoBoxes("82\t218\t69\t73\r\n86.5\t216\t69\t73.25\r\n");  // tab, CRLF (Girl, Dog)
  expectTwoBoxes("82\t218\t69\t73\n86.5\t216\t69\t73.25");        // tab, no final newline (Jogging)
  expectTwoBoxes("82 218 69 73\n86.5 216 69 73.25\n");            // space
  expectTwoBoxes("82, 218, 69, 73\r\n86.5 ,216 ,69 ,73.25");      // comma + space, CRLF, no final
  expectTwoBoxes("82;218;69;73\n86.5;216;69;73.25\n\n\r\n");      // semicolon, trailing blank lines
  expectTwoBoxes("82,218,69,73,extra\n86.5,216,69,73.25,0\n");    // fields after the 4th ignored
}

TEST(GroundTruthParser, KeepsFrameNumbersOnBadAndBlankLines) {
  const std::vector<cv::Rect2d> b =
      sht::parseGroundTruth("1,2,3,4\nNaN,NaN,NaN,NaN\n\nx,2,3,4\n1,2,3\n5,6,7,8\n");
  ASSERT_EQ(b.size(), 6u);
  EXPECT_EQ(b[0], cv::Rect2d(1, 2, 3, 4));
  for (size_t i = 1; i <= 4; ++i) EXPECT_TRUE(std::isnan(b[i].x)) << i;  // NaN, blank, x, 3 fields
  EXPECT_EQ(b[5], cv::Rect2d(5, 6, 7, 8));
  EXPECT_TRUE(sht::parseGroundTruth("").empty());
  EXPECT_TRUE(sht::parseGroundTruth("\r\n\n").empty());
}

// ---- sequence folders --------------------------------------------------------------------------

namespace {
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

void writeFrames(const fs::path& img, int n) {
  fs::create_directories(img);
  for (int i = 1; i <= n; ++i) {
    char name[16];
    std::snprintf(name, sizeof(name), "%04d.png", i);
    cv::imwrite((img / name).string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar(i, 0, 0)));
  }
}
}  // namespace

TEST(SequenceLoading, MultiTargetFolderGivesOneSequencePerTarget) {
  TempDir dir("sht_test_jogging");
  const fs::path seq = dir.path / "Jogging";
  writeFrames(seq / "img", 3);
  writeFile(seq / "groundtruth_rect.1.txt", "1\t1\t2\t2\r\n2\t2\t2\t2\r\n3\t3\t2\t2");
  writeFile(seq / "groundtruth_rect.2.txt", "5,5,3,3\n6,5,3,3\n7,5,3,3\n");
  std::vector<sht::Sequence> seqs;
  std::string error;
  ASSERT_TRUE(sht::loadSequences(seq.string(), "", &seqs, &error)) << error;
  ASSERT_EQ(seqs.size(), 2u);
  EXPECT_EQ(seqs[0].name, "Jogging-1");
  EXPECT_EQ(seqs[1].name, "Jogging-2");
  ASSERT_EQ(seqs[0].frames.size(), 3u);
  EXPECT_EQ(fs::path(seqs[0].frames[0]).filename(), "0001.png");
  EXPECT_EQ(fs::path(seqs[0].frames[2]).filename(), "0003.png");
  EXPECT_EQ(seqs[1].frames, seqs[0].frames);
  ASSERT_EQ(seqs[0].groundtruth.size(), 3u);
  EXPECT_EQ(seqs[0].groundtruth[2], cv::Rect2d(3, 3, 2, 2));
  ASSERT_EQ(seqs[1].groundtruth.size(), 3u);
  EXPECT_EQ(seqs[1].groundtruth[1], cv::Rect2d(6, 5, 3, 3));
}

TEST(SequenceLoading, SingleTargetOverrideAndErrors) {
  TempDir dir("sht_test_single");
  const fs::path seq = dir.path / "Bird";
  writeFrames(seq / "img", 2);
  writeFile(seq / "groundtruth_rect.txt", "1,1,4,4\n2,1,4,4\n");
  writeFile(dir.path / "other.txt", "3 3 2 2\n4 3 2 2\n");
  std::vector<sht::Sequence> seqs;
  std::string error;
  ASSERT_TRUE(sht::loadSequences(seq.string() + "/", "", &seqs, &error)) << error;
  ASSERT_EQ(seqs.size(), 1u);
  EXPECT_EQ(seqs[0].name, "Bird");
  EXPECT_EQ(seqs[0].groundtruth[1], cv::Rect2d(2, 1, 4, 4));
  ASSERT_TRUE(sht::loadSequences(seq.string(), (dir.path / "other.txt").string(), &seqs, &error));
  EXPECT_EQ(seqs[0].groundtruth[0], cv::Rect2d(3, 3, 2, 2));

  EXPECT_FALSE(sht::loadSequences((dir.path / "missing").string(), "", &seqs, &error));
  EXPECT_NE(error.find("no frames"), std::string::npos) << error;
  EXPECT_FALSE(sht::loadSequences(seq.string(), (dir.path / "nope.txt").string(), &seqs, &error));
  EXPECT_NE(error.find("nope.txt"), std::string::npos) << error;
}

TEST(SequenceLoading, WriteBoxesRoundTripsThroughTheParser) {
  TempDir dir("sht_test_write");
  const std::vector<cv::Rect2d> boxes = {{1.25, 2, 3, 4}, {5, 6.5, 7, 8.75}};
  const fs::path p = dir.path / "boxes.txt";
  ASSERT_TRUE(sht::writeBoxes(p.string(), boxes));
  std::vector<cv::Rect2d> back;
  std::string error;
  ASSERT_TRUE(sht::readGroundTruth(p.string(), &back, &error)) << error;
  EXPECT_EQ(back, boxes);
  EXPECT_FALSE(sht::writeBoxes((dir.path / "no" / "such" / "dir.txt").string(), boxes));
}
