#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sht {

bool validBox(const cv::Rect2d& b) {
  return std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.width) &&
         std::isfinite(b.height) && b.width > 0 && b.height > 0;
}

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  if (!validBox(a) || !validBox(b)) return 0.0;
  const double x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const double x1 = std::min(a.x + a.width, b.x + b.width);
  const double y1 = std::min(a.y + a.height, b.y + b.height);
  const double inter = std::max(0.0, x1 - x0) * std::max(0.0, y1 - y0);
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

double centreError(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double ax = a.x + (a.width - 1) / 2.0, ay = a.y + (a.height - 1) / 2.0;
  const double bx = b.x + (b.width - 1) / 2.0, by = b.y + (b.height - 1) / 2.0;
  return std::hypot(ax - bx, ay - by);
}

Scores scoreTrack(const std::vector<cv::Rect2d>& track, const std::vector<cv::Rect2d>& truth,
                  cv::Size frame_size) {
  Scores s;
  const size_t n = std::min(track.size(), truth.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.frame_iou.assign(n, nan);
  s.frame_centre_error.assign(n, nan);
  s.success.assign(kSuccessThresholds, 0.0);
  s.precision.assign(kPrecisionThresholds, 0.0);

  // Centre error charged for a frame without a tracker box (see the header).
  double missing_error = 0.0;
  if (frame_size.width > 0 && frame_size.height > 0) {
    missing_error = std::hypot(frame_size.width, frame_size.height);
  } else {
    double w = 0.0, h = 0.0;
    for (size_t i = 0; i < n; ++i) {
      if (!validBox(truth[i])) continue;
      w = std::max(w, truth[i].x + truth[i].width);
      h = std::max(h, truth[i].y + truth[i].height);
    }
    missing_error = std::hypot(w, h);
  }

  double sum_iou = 0.0, sum_err = 0.0, sum_iou_true_size = 0.0, sum_log_size = 0.0;
  int sized = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!validBox(truth[i])) continue;
    const bool has_box = validBox(track[i]);
    const double o = iou(track[i], truth[i]);
    if (has_box) {
      // The truth's box moved to the tracker's centre (the same centre convention as above).
      const cv::Rect2d moved(track[i].x + (track[i].width - truth[i].width) / 2.0,
                             track[i].y + (track[i].height - truth[i].height) / 2.0,
                             truth[i].width, truth[i].height);
      sum_iou_true_size += iou(moved, truth[i]);
      sum_log_size += 0.5 * std::log(track[i].area() / truth[i].area());
      ++sized;
    }
    const double e = has_box ? centreError(track[i], truth[i]) : missing_error;
    s.frame_iou[i] = o;
    s.frame_centre_error[i] = e;
    ++s.frames;
    if (!has_box) ++s.missing;
    sum_iou += o;
    sum_err += e;
    for (int t = 0; t < kSuccessThresholds; ++t) {
      if (o > t * 0.05) s.success[static_cast<size_t>(t)] += 1.0;
    }
    if (!has_box) continue;  // no box fails every precision threshold
    for (int t = 0; t < kPrecisionThresholds; ++t) {
      if (e <= t) s.precision[static_cast<size_t>(t)] += 1.0;
    }
  }
  if (s.frames == 0) return s;
  for (double& v : s.success) v /= s.frames;
  for (double& v : s.precision) v /= s.frames;
  s.mean_iou = sum_iou / s.frames;
  s.mean_centre_error = sum_err / s.frames;
  s.iou_true_size = sum_iou_true_size / s.frames;
  if (sized > 0) s.size_ratio = std::exp(sum_log_size / sized);
  s.precision20 = s.precision[20];
  double auc = 0.0;
  for (double v : s.success) auc += v;
  s.auc = auc / static_cast<double>(s.success.size());
  return s;
}

Scores averageScores(const std::vector<Scores>& per_sequence) {
  Scores m;
  m.success.assign(kSuccessThresholds, 0.0);
  m.precision.assign(kPrecisionThresholds, 0.0);
  if (per_sequence.empty()) return m;
  const double k = static_cast<double>(per_sequence.size());
  double sum_log_size = 0.0;
  int sized = 0;
  for (const Scores& s : per_sequence) {
    m.iou_true_size += s.iou_true_size / k;
    if (std::isfinite(s.size_ratio) && s.size_ratio > 0.0) {
      sum_log_size += std::log(s.size_ratio);
      ++sized;
    }
    m.frames += s.frames;
    m.missing += s.missing;
    m.mean_iou += s.mean_iou / k;
    m.auc += s.auc / k;
    m.precision20 += s.precision20 / k;
    m.mean_centre_error += s.mean_centre_error / k;
    for (size_t t = 0; t < m.success.size() && t < s.success.size(); ++t) {
      m.success[t] += s.success[t] / k;
    }
    for (size_t t = 0; t < m.precision.size() && t < s.precision.size(); ++t) {
      m.precision[t] += s.precision[t] / k;
    }
  }
  if (sized > 0) m.size_ratio = std::exp(sum_log_size / sized);
  return m;
}

double StatusScores::falseTrackingShare() const {
  return tracking > 0 ? double(false_tracking) / tracking
                      : std::numeric_limits<double>::quiet_NaN();
}

double StatusScores::missedShare() const {
  return overlapping > 0 ? double(missed) / overlapping : std::numeric_limits<double>::quiet_NaN();
}

StatusScores scoreStatus(const std::vector<double>& frame_iou, const std::vector<char>& tracking) {
  StatusScores s;
  const size_t n = std::min(frame_iou.size(), tracking.size());
  for (size_t i = 1; i < n; ++i) {  // frame 0 is the init frame: its box is the truth
    const double o = frame_iou[i];
    if (!std::isfinite(o)) continue;
    const bool reported = tracking[i] != 0;
    ++s.frames;
    if (reported) {
      ++s.tracking;
      if (o < kFalseTrackingIou) ++s.false_tracking;
    }
    if (o >= kMissedIou) {
      ++s.overlapping;
      if (!reported) ++s.missed;
    }
  }
  return s;
}

StatusScores sumStatus(const std::vector<StatusScores>& per_sequence) {
  StatusScores m;
  for (const StatusScores& s : per_sequence) {
    m.frames += s.frames;
    m.tracking += s.tracking;
    m.false_tracking += s.false_tracking;
    m.overlapping += s.overlapping;
    m.missed += s.missed;
  }
  return m;
}

}  // namespace sht
