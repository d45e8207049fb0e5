#include "sht_tracker/ros/overlay.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace sht_tracker {

cv::Mat drawOverlay(const cv::Mat& frame, const sht::TrackResult& result, bool has_estimate) {
  cv::Mat canvas;
  if (frame.channels() == 1) {
    cv::cvtColor(frame, canvas, cv::COLOR_GRAY2BGR);
  } else {
    canvas = frame.clone();
  }
  if (has_estimate) {
    for (const sht::AffineState& c : result.candidates) {
      cv::circle(canvas, cv::Point(int(std::lround(c.cx)), int(std::lround(c.cy))), 3,
                 cv::Scalar(255, 0, 255), -1);
    }
    std::vector<cv::Point> quad;
    for (const cv::Point2d& p : result.corners) {
      quad.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
    }
    const cv::Scalar colour = result.status == sht::TrackStatus::kTracking ? cv::Scalar(0, 0, 255)
                              : result.status == sht::TrackStatus::kLowConfidence
                                  ? cv::Scalar(0, 200, 255)
                                  : cv::Scalar(128, 128, 128);
    cv::polylines(canvas, quad, true, colour, 2);
  }
  char text[160];
  if (has_estimate) {
    std::snprintf(text, sizeof(text), "%s conf %.2f %s", sht::toString(result.status),
                  result.confidence, sht::toString(result.search_case));
  } else {
    std::snprintf(text, sizeof(text), "%s", sht::toString(result.status));
  }
  cv::putText(canvas, text, cv::Point(5, 15), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0),
              3);
  cv::putText(canvas, text, cv::Point(5, 15), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(255, 255, 255), 1);
  return canvas;
}

cv::Mat saliencyToMono8(const cv::Mat& saliency, cv::Size frame_size) {
  if (saliency.empty()) return cv::Mat();
  cv::Mat grey = saliency;
  if (grey.channels() != 1) cv::cvtColor(saliency, grey, cv::COLOR_BGR2GRAY);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(grey, &lo, &hi);
  cv::Mat eight;
  // Scaled by the maximum (not min-max) so that an all-equal map shows as flat.
  grey.convertTo(eight, CV_8U, hi > 0.0 && std::isfinite(hi) ? 255.0 / hi : 0.0);
  if (frame_size.width > 0 && frame_size.height > 0 && eight.size() != frame_size) {
    cv::Mat resized;
    cv::resize(eight, resized, frame_size, 0, 0, cv::INTER_LINEAR);
    return resized;
  }
  return eight;
}

cv::Mat superpixelsToBgr8(const cv::Mat& segmentation) {
  if (segmentation.empty()) return cv::Mat();
  cv::Mat eight;
  if (segmentation.depth() != CV_8U) {
    segmentation.convertTo(eight, CV_8U);
  } else {
    eight = segmentation;
  }
  if (eight.channels() == 1) {
    cv::Mat bgr;
    cv::cvtColor(eight, bgr, cv::COLOR_GRAY2BGR);
    return bgr;
  }
  if (eight.channels() == 4) {
    cv::Mat bgr;
    cv::cvtColor(eight, bgr, cv::COLOR_BGRA2BGR);
    return bgr;
  }
  return eight;
}

}  // namespace sht_tracker
