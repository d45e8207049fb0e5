#include "overlay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "sht_tracker/geometry.hpp"
#include "sht_tracker/superpixel_matching.hpp"

namespace sht_tracker {

namespace {

std::vector<cv::Point> quadPoints(const std::array<cv::Point2d, 4>& corners) {
  std::vector<cv::Point> quad;
  for (const cv::Point2d& p : corners) quad.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
  return quad;
}

// White text on a black outline, readable on any background.
void label(cv::Mat* canvas, const std::string& text, cv::Point at, double scale = 0.45) {
  cv::putText(*canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3);
  cv::putText(*canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1);
}

bool finiteState(const sht::AffineState& s) {
  return std::isfinite(s.cx) && std::isfinite(s.cy) && std::isfinite(s.rotation) &&
         std::isfinite(s.scale) && std::isfinite(s.aspect) && std::isfinite(s.skew);
}

// Tracking red, low confidence orange, lost grey.
cv::Scalar statusColour(sht::TrackStatus status) {
  return status == sht::TrackStatus::kTracking        ? cv::Scalar(0, 0, 255)
         : status == sht::TrackStatus::kLowConfidence ? cv::Scalar(0, 200, 255)
                                                      : cv::Scalar(128, 128, 128);
}

cv::Mat bgrCopy(const cv::Mat& frame) {
  cv::Mat canvas;
  if (frame.channels() == 1) {
    cv::cvtColor(frame, canvas, cv::COLOR_GRAY2BGR);
  } else {
    canvas = frame.clone();
  }
  return canvas;
}

void drawCandidates(cv::Mat* canvas, const sht::TrackResult& result) {
  for (const sht::AffineState& c : result.candidates) {
    cv::circle(*canvas, cv::Point(int(std::lround(c.cx)), int(std::lround(c.cy))), 3,
               cv::Scalar(255, 0, 255), -1);
  }
}

// "<status> conf <c> <search case>", or the status alone without an estimate.
std::string statusText(const sht::TrackResult& result, bool has_estimate) {
  char text[160];
  if (has_estimate) {
    std::snprintf(text, sizeof(text), "%s conf %.2f %s", sht::toString(result.status),
                  result.confidence, sht::toString(result.search_case));
  } else {
    std::snprintf(text, sizeof(text), "%s", sht::toString(result.status));
  }
  return text;
}

}  // namespace

cv::Mat drawOverlay(const cv::Mat& frame, const sht::TrackResult& result, bool has_estimate,
                    const cv::Rect2d* truth) {
  cv::Mat canvas = bgrCopy(frame);
  if (truth && std::isfinite(truth->x)) {
    cv::rectangle(canvas, cv::Rect(cv::Point(int(truth->x), int(truth->y)),
                                   cv::Size(int(truth->width), int(truth->height))),
                  cv::Scalar(0, 255, 0), 1);
  }
  if (has_estimate) {
    drawCandidates(&canvas, result);
    cv::polylines(canvas, quadPoints(result.corners), true, statusColour(result.status), 2);
  }
  label(&canvas, statusText(result, has_estimate), cv::Point(5, 15));
  return canvas;
}

cv::Mat drawTargetsOverlay(const cv::Mat& frame, const std::vector<OverlayTarget>& targets,
                           int candidates_of) {
  cv::Mat canvas = bgrCopy(frame);
  for (const OverlayTarget& t : targets) {
    if (t.has_estimate && t.id == candidates_of) drawCandidates(&canvas, t.result);
  }
  for (const OverlayTarget& t : targets) {
    if (!t.has_estimate) continue;
    const std::vector<cv::Point> quad = quadPoints(t.result.corners);
    cv::polylines(canvas, quad, true, statusColour(t.result.status), 2);
    // The id just above the top-left corner (below it when that is off the frame).
    const cv::Point corner = quad[0];
    label(&canvas, std::to_string(t.id),
          cv::Point(corner.x, corner.y - 5 >= 12 ? corner.y - 5 : corner.y + 16));
  }
  // One line per target, 18 px apart, as far down as the frame allows.
  int y = 15;
  for (const OverlayTarget& t : targets) {
    if (y > canvas.rows - 3) break;
    label(&canvas, std::to_string(t.id) + ": " + statusText(t.result, t.has_estimate),
          cv::Point(5, y));
    y += 18;
  }
  return canvas;
}

cv::Mat drawSaliency(const cv::Mat& saliency, const cv::Mat& binary, cv::Size frame_size,
                     const sht::TrackResult& result, int template_size, double tau_low,
                     double tau_high) {
  const cv::Mat grey = saliencyToMono8(saliency, frame_size);
  if (grey.empty()) return cv::Mat();
  cv::Mat canvas;
  cv::cvtColor(grey, canvas, cv::COLOR_GRAY2BGR);
  if (!binary.empty()) {
    cv::Mat regions;
    cv::resize(binary, regions, canvas.size(), 0, 0, cv::INTER_NEAREST);
    if (regions.type() != CV_8UC1) regions.convertTo(regions, CV_8U);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(regions, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(canvas, contours, -1, cv::Scalar(255, 255, 0), 1);
  }
  const bool to_candidate = result.search_case == sht::SearchCase::kAcceptCandidate ||
                            result.search_case == sht::SearchCase::kLocalAtCandidate;
  // The core does not say which candidate won; the search went to it, so the estimate lies at
  // (case 1) or near (case 2, the local search around it) the chosen one.
  int chosen = -1;
  double best = 0.0;
  for (size_t i = 0; to_candidate && i < result.candidates.size(); ++i) {
    const double d = std::hypot(result.candidates[i].cx - result.state.cx,
                                result.candidates[i].cy - result.state.cy);
    if (chosen < 0 || d < best) {
      chosen = int(i);
      best = d;
    }
  }
  for (size_t i = 0; i < result.candidates.size(); ++i) {
    const sht::AffineState& c = result.candidates[i];
    if (!finiteState(c)) continue;
    const bool is_chosen = int(i) == chosen;
    cv::polylines(canvas, quadPoints(sht::stateCorners(c, template_size)), true,
                  is_chosen ? cv::Scalar(255, 0, 255) : cv::Scalar(0, 255, 255), is_chosen ? 3 : 1);
    label(&canvas, std::to_string(i + 1),
          cv::Point(int(std::lround(c.cx)) + 3, int(std::lround(c.cy)) - 3), 0.4);
  }
  if (finiteState(result.state)) {
    cv::polylines(canvas, quadPoints(result.corners), true, cv::Scalar(0, 255, 0), 2);
  }
  // No thresholds in the case names: the dual local search and the translation filter's veto
  // can also end in case 3 (global_search.cpp, tracker.cpp).
  const char* names[] = {"case 0: local search only (global search off)",
                         "case 1: candidate accepted (theta* > tau_high)",
                         "case 2: local search at the candidate",
                         "case 3: local search at the last estimate"};
  const int k = int(result.search_case);
  char text[200];
  std::snprintf(text, sizeof(text), "%zu candidates, theta* %.3f (tau_low %.3f, tau_high %.3f)",
                result.candidates.size(), result.best_candidate_confidence, tau_low, tau_high);
  label(&canvas, k >= 0 && k < 4 ? names[k] : "no search", cv::Point(5, 15));
  label(&canvas, text, cv::Point(5, 33));
  return canvas;
}

cv::Rect searchRegion(const sht::TrackResult& result, cv::Size frame_size,
                      const sht::Params& params) {
  if (!finiteState(result.state) || frame_size.width <= 0 || frame_size.height <= 0) {
    return cv::Rect();
  }
  double x0 = result.corners[0].x, x1 = x0, y0 = result.corners[0].y, y1 = y0;
  for (const cv::Point2d& p : result.corners) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  const cv::Rect2d box(x0, y0, x1 - x0, y1 - y0);
  const double mx = 3.0 * params.sigma_x, my = 3.0 * params.sigma_y;
  const cv::Rect2d wide(box.x - mx, box.y - my, box.width + 2.0 * mx, box.height + 2.0 * my);
  const cv::Rect2d clipped = wide & cv::Rect2d(0, 0, frame_size.width, frame_size.height);
  if (clipped.width < 2.0 || clipped.height < 2.0) return cv::Rect();
  const int left = int(std::floor(clipped.x)), top = int(std::floor(clipped.y));
  const int right = std::min(frame_size.width, int(std::ceil(clipped.x + clipped.width)));
  const int bottom = std::min(frame_size.height, int(std::ceil(clipped.y + clipped.height)));
  return cv::Rect(left, top, right - left, bottom - top);
}

std::vector<double> superpixelSimilarities(const cv::Mat& bgr, const cv::Mat& labels,
                                           const Eigen::VectorXf& histogram,
                                           const sht::Params& params) {
  double max_label = -1.0;
  if (!labels.empty()) cv::minMaxLoc(labels, nullptr, &max_label);
  const int n = int(max_label) + 1;
  std::vector<cv::Vec3d> sums(size_t(std::max(n, 0)), cv::Vec3d(0, 0, 0));
  std::vector<int> counts(sums.size(), 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const cv::Vec3b* c = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < labels.cols; ++x) {
      if (l[x] < 0) continue;
      sums[size_t(l[x])] += cv::Vec3d(c[x][0], c[x][1], c[x][2]);
      ++counts[size_t(l[x])];
    }
  }
  std::vector<double> similarity(sums.size(), 0.0);
  for (size_t i = 0; i < sums.size(); ++i) {
    if (counts[i] == 0) continue;
    // Mean BGR → HSV in [0, 1], as the matcher takes a superpixel's colour (no hue averaging).
    const cv::Vec3d m = sums[i] * (1.0 / (255.0 * counts[i]));
    cv::Mat one(1, 1, CV_32FC3, cv::Scalar(m[0], m[1], m[2]));
    cv::cvtColor(one, one, cv::COLOR_BGR2HSV);
    cv::Vec3f hsv = one.at<cv::Vec3f>(0, 0);
    hsv[0] = std::min(std::max(hsv[0] / 360.0f, 0.0f), 1.0f);
    similarity[i] = sht::cosineSimilarity(
        sht::softHsvHistogram({hsv}, params.histogram_sharpness), histogram);
  }
  return similarity;
}

bool canDrawSuperpixels(cv::Size frame_size, const sht::TrackResult& result,
                        const Eigen::VectorXf& histogram, const sht::Params& params) {
  return frame_size.area() > 0 && histogram.size() == sht::kHistogramLength &&
         searchRegion(result, frame_size, params).area() > 0;
}

cv::Mat drawSuperpixels(const cv::Mat& frame, const sht::TrackResult& result,
                        const Eigen::VectorXf& histogram, const sht::Params& params) {
  if (frame.empty() || !canDrawSuperpixels(frame.size(), result, histogram, params)) {
    return cv::Mat();
  }
  const cv::Rect region = searchRegion(result, frame.size(), params);
  cv::Mat bgr;
  if (frame.channels() == 1) {
    cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR);
  } else {
    bgr = frame;
  }
  cv::Mat canvas = bgr * 0.4;  // dimmed outside the region
  const cv::Mat crop = bgr(region).clone();
  // The tracker's superpixel scale: num_superpixels regions across the target's box.
  const double box_area = std::max(4.0, result.box.width * result.box.height);
  const double side = std::min(region.width, region.height);
  sht::Params p = params;
  p.num_superpixels = std::max(1, int(std::lround(side * side * params.num_superpixels / box_area)));
  cv::Mat labels;
  sht::SuperpixelMatcher::superpixelColours(crop, p, &labels);
  if (labels.empty()) return cv::Mat();
  const std::vector<double> similarity = superpixelSimilarities(crop, labels, histogram, params);
  // L_h compares H, S and V together, so even other hues score well above 0: the colours span
  // the region's range (the legend says which), else every superpixel would look alike.
  double lo = 1.0, hi = 0.0;
  for (double v : similarity) {
    if (v <= 0.0) continue;  // no pixel, or nothing in common
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (hi < lo) lo = hi = 0.0;
  if (hi - lo < 0.05) lo = std::max(0.0, hi - 0.05);
  const double span = std::max(1e-9, hi - lo);
  cv::Mat level(crop.size(), CV_8UC1);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    uint8_t* out = level.ptr<uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x) {
      out[x] = l[x] >= 0 ? cv::saturate_cast<uint8_t>(255.0 * (similarity[size_t(l[x])] - lo) / span)
                         : 0;
    }
  }
  cv::Mat colours;
  cv::applyColorMap(level, colours, cv::COLORMAP_JET);
  cv::Mat blended;
  cv::addWeighted(crop, 0.45, colours, 0.55, 0.0, blended);
  // Outlines: a pixel whose right or lower neighbour has another label.
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const int* below = labels.ptr<int>(std::min(y + 1, labels.rows - 1));
    cv::Vec3b* out = blended.ptr<cv::Vec3b>(y);
    for (int x = 0; x < labels.cols; ++x) {
      if (l[x] != l[std::min(x + 1, labels.cols - 1)] || l[x] != below[x]) {
        out[x] = cv::Vec3b(255, 255, 255);
      }
    }
  }
  blended.copyTo(canvas(region));
  cv::rectangle(canvas, region, cv::Scalar(255, 255, 255), 1);
  cv::polylines(canvas, quadPoints(result.corners), true, cv::Scalar(255, 255, 255), 2);
  // Legend: the colour scale, 0 .. 1 similarity to the template.
  const int bar_w = std::min(120, canvas.cols - 10), bar_h = 8;
  if (bar_w > 10 && canvas.rows > 45) {
    cv::Mat ramp(1, bar_w, CV_8UC1);
    for (int x = 0; x < bar_w; ++x) ramp.at<uint8_t>(0, x) = uint8_t(255 * x / (bar_w - 1));
    cv::Mat ramp_colours;
    cv::applyColorMap(ramp, ramp_colours, cv::COLORMAP_JET);
    cv::resize(ramp_colours, ramp_colours, cv::Size(bar_w, bar_h), 0, 0, cv::INTER_NEAREST);
    ramp_colours.copyTo(canvas(cv::Rect(5, 22, bar_w, bar_h)));
  }
  char text[160];
  std::snprintf(text, sizeof(text),
                "superpixel colour similarity L_h to the template: blue %.2f .. red %.2f (%d)", lo,
                hi, int(similarity.size()));
  label(&canvas, text, cv::Point(5, 15));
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
