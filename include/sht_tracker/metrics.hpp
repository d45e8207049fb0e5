// OTB one-pass evaluation: IoU, success curve and AUC, precision curve, centre error.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace sht {

/// Intersection over union of two boxes (0 if either has no area).
double iou(const cv::Rect2d& a, const cv::Rect2d& b);
/// Distance of the OTB centres (x + (w−1)/2, y + (h−1)/2).
double centreError(const cv::Rect2d& a, const cv::Rect2d& b);

struct Scores {
  int frames = 0;            ///< frames scored (ground truth valid)
  double mean_iou = 0.0;
  double auc = 0.0;          ///< mean of the success curve over 21 thresholds 0, 0.05, .., 1
  double precision20 = 0.0;  ///< fraction of frames with centre error ≤ 20 px
  double mean_centre_error = 0.0;
  std::vector<double> success;    ///< fraction with IoU > t, t = 0, 0.05, .., 1
  std::vector<double> precision;  ///< fraction with centre error ≤ t, t = 0, 1, .., 50
};

/// Scores a track against ground truth frame by frame. Frames whose ground truth has NaN or
/// non-positive size are skipped (OTB marks absent targets so); a tracker box with no area
/// counts as IoU 0 and the largest centre error of the frame diagonal.
Scores scoreTrack(const std::vector<cv::Rect2d>& track, const std::vector<cv::Rect2d>& truth);

}  // namespace sht
