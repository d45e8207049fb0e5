#include "sht_tracker/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace sht {
namespace {
bool validBox(const cv::Rect2d& b) {
  return std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.width) &&
         std::isfinite(b.height) && b.width > 0 && b.height > 0;
}
}  // namespace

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

Scores scoreTrack(const std::vector<cv::Rect2d>& track, const std::vector<cv::Rect2d>& truth) {
  Scores s;
  std::vector<double> ious, errors;
  const size_t n = std::min(track.size(), truth.size());
  for (size_t i = 0; i < n; ++i) {
    if (!validBox(truth[i])) continue;
    const double o = iou(track[i], truth[i]);
    double e = 0.0;
    if (validBox(track[i])) {
      e = centreError(track[i], truth[i]);
    } else {
      e = std::hypot(truth[i].width, truth[i].height) + 1e6;  // no box: beyond every threshold
    }
    ious.push_back(o);
    errors.push_back(e);
  }
  s.frames = static_cast<int>(ious.size());
  s.success.assign(21, 0.0);
  s.precision.assign(51, 0.0);
  if (s.frames == 0) return s;
  double sum_iou = 0.0, sum_err = 0.0;
  for (size_t i = 0; i < ious.size(); ++i) {
    sum_iou += ious[i];
    sum_err += std::min(errors[i], 1e6);
    for (int t = 0; t <= 20; ++t) {
      if (ious[i] > t * 0.05) s.success[static_cast<size_t>(t)] += 1.0;
    }
    for (int t = 0; t <= 50; ++t) {
      if (errors[i] <= t) s.precision[static_cast<size_t>(t)] += 1.0;
    }
  }
  for (double& v : s.success) v /= s.frames;
  for (double& v : s.precision) v /= s.frames;
  s.mean_iou = sum_iou / s.frames;
  s.mean_centre_error = sum_err / s.frames;
  s.precision20 = s.precision[20];
  double auc = 0.0;
  for (double v : s.success) auc += v;
  s.auc = auc / s.success.size();
  return s;
}

}  // namespace sht
