// Debug images of the tracker nodelet (~debug/overlay, ~debug/saliency, ~debug/superpixels).
#pragma once

#include <opencv2/core.hpp>

#include "sht_tracker/types.hpp"

namespace sht_tracker {

/// BGR copy of `frame` (CV_8UC3 or CV_8UC1) with the saliency candidates (magenta dots), the
/// tracked quadrilateral (red: tracking, orange: low confidence, grey: lost) and a status line.
/// Without an estimate only the status line is drawn.
cv::Mat drawOverlay(const cv::Mat& frame, const sht::TrackResult& result, bool has_estimate);

/// The core's saliency map (CV_32F, any range) as mono8 scaled by its maximum and resized to
/// `frame_size` so that it lies over the image; empty if the map is empty.
cv::Mat saliencyToMono8(const cv::Mat& saliency, cv::Size frame_size);

/// The superpixel segmentation image as BGR8 (grey images are expanded); empty if empty.
cv::Mat superpixelsToBgr8(const cv::Mat& segmentation);

}  // namespace sht_tracker
