// OTB one-pass evaluation: IoU, success curve and AUC, precision curve, centre error; and how
// the tracker's reported status agrees with the overlap (false tracking, missed).
//
// The thresholds follow the OTB toolkit (Wu et al., TPAMI 2015): success = fraction of frames
// with overlap > t for t = 0, 0.05, .., 1 (21 values), AUC = their mean; precision = fraction of
// frames with centre error ≤ t px for t = 0, 1, .., 50. Every tracker in sht_bench and sht_track
// is scored by scoreTrack below, so all numbers come from the same code.
#pragma once

#include <limits>
#include <vector>

#include <opencv2/core.hpp>

namespace sht {

/// Number of overlap thresholds of the success curve (t = 0, 0.05, .., 1).
constexpr int kSuccessThresholds = 21;
/// Number of centre-error thresholds of the precision curve (t = 0, 1, .., 50 px).
constexpr int kPrecisionThresholds = 51;

/// True when every field is finite and width and height are positive.
bool validBox(const cv::Rect2d& box);
/// Intersection over union of two boxes (0 if either has no area or a NaN field).
double iou(const cv::Rect2d& a, const cv::Rect2d& b);
/// Distance of the OTB centres (x + (w−1)/2, y + (h−1)/2).
double centreError(const cv::Rect2d& a, const cv::Rect2d& b);

struct Scores {
  int frames = 0;   ///< frames scored (ground truth valid)
  int missing = 0;  ///< scored frames where the tracker gave no valid box
  double mean_iou = 0.0;
  double auc = 0.0;          ///< mean of the success curve over 21 thresholds 0, 0.05, .., 1
  double precision20 = 0.0;  ///< fraction of frames with centre error ≤ 20 px
  double mean_centre_error = 0.0;
  /// Where the overlap is lost, position or size (diagnostics; neither feeds back into a
  /// tracker). iou_true_size: mean IoU of a box of the truth's size placed at the tracker's
  /// centre, i.e. the overlap the position alone would give (0 where there is no tracker box).
  double iou_true_size = 0.0;
  /// Geometric mean over the frames with a tracker box of sqrt(tracked area / true area): above
  /// 1 the boxes are too large, below too small. NaN when no frame has a box.
  double size_ratio = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> success;    ///< fraction with IoU > t, t = 0, 0.05, .., 1
  std::vector<double> precision;  ///< fraction with centre error ≤ t, t = 0, 1, .., 50
  /// Per input frame (index = frame): IoU and centre error, NaN where the ground truth is
  /// invalid (frame not scored). Same length as the shorter of track and truth.
  std::vector<double> frame_iou;
  std::vector<double> frame_centre_error;
};

/// Scores a track against ground truth frame by frame (both in the same convention, e.g. OTB's
/// 1-based top-left). Only the first min(track, truth) frames are scored. Frames whose ground
/// truth has NaN or non-positive size are skipped (OTB marks absent targets so).
///
/// A tracker box with no area (or a NaN field) counts as IoU 0 and fails every precision
/// threshold; its centre error in the mean is the diagonal of `frame_size` or, when that is
/// empty, the diagonal of the smallest frame holding every ground-truth box (x + w, y + h) —
/// the largest error a box inside the frame could have.
Scores scoreTrack(const std::vector<cv::Rect2d>& track, const std::vector<cv::Rect2d>& truth,
                  cv::Size frame_size = cv::Size());

/// Mean over sequences, as the OTB toolkit averages per-sequence curves: every scalar and every
/// curve point is the unweighted mean of the inputs (size_ratio: the geometric mean of the
/// finite ones); frames and missing are summed; the per-frame vectors are left empty. An empty
/// input gives zero curves.
Scores averageScores(const std::vector<Scores>& per_sequence);

/// IoU below which a frame the tracker reports as tracking counts as false tracking.
constexpr double kFalseTrackingIou = 0.1;
/// IoU from which a frame the tracker reports as not tracking counts as missed.
constexpr double kMissedIou = 0.5;

/// How well a tracker's own status agrees with the overlap. `tracking[i]` is true when the
/// tracker reported "tracking" on frame i (SHT: status kTracking, so low confidence and lost are
/// both "not tracking"; OpenCV: update() returned true). Frame 0 (init) is never counted, nor a
/// frame whose IoU is NaN (ground truth not scored).
struct StatusScores {
  int frames = 0;          ///< frames counted (from frame 1 on, IoU finite)
  int tracking = 0;        ///< of them, reported tracking
  int false_tracking = 0;  ///< reported tracking with IoU < kFalseTrackingIou
  int overlapping = 0;     ///< IoU >= kMissedIou
  int missed = 0;          ///< IoU >= kMissedIou and reported not tracking
  /// false_tracking / tracking: the share of the "tracking" reports that were wrong; NaN when
  /// no frame was reported tracking.
  double falseTrackingShare() const;
  /// missed / overlapping: the share of the well-tracked frames the tracker disowned; NaN when
  /// no frame reached the IoU.
  double missedShare() const;
};

/// Counts the status against `frame_iou` (Scores::frame_iou) over the common length.
StatusScores scoreStatus(const std::vector<double>& frame_iou, const std::vector<char>& tracking);

/// Sums the counts (a pooled share over all frames, so that a sequence with no frame reported
/// tracking does not make the share undefined).
StatusScores sumStatus(const std::vector<StatusScores>& per_sequence);

}  // namespace sht
