// Debug images of a track, without ROS (the library sht_draw): the overlay sht_track writes to
// its video and the nodelet publishes on ~debug/overlay, and the nodelet's ~debug/saliency and
// ~debug/superpixels.
// (Namespace sht_tracker, the package's, as the nodelet that publishes them.)
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sht_tracker/params.hpp"
#include "sht_tracker/types.hpp"

namespace sht_tracker {

/// BGR copy of `frame` (CV_8UC3 or CV_8UC1) with the saliency candidates (magenta dots), the
/// tracked quadrilateral (red: tracking, orange: low confidence, grey: lost) and a status line.
/// Without an estimate only the status line is drawn. `truth` (0-based; none if null or NaN)
/// is drawn first as a green rectangle.
cv::Mat drawOverlay(const cv::Mat& frame, const sht::TrackResult& result, bool has_estimate,
                    const cv::Rect2d* truth = nullptr);

/// One target of drawTargetsOverlay.
struct OverlayTarget {
  int id = 0;
  sht::TrackResult result;
  bool has_estimate = false;
};

/// The overlay of several targets (the nodelet's ~debug/overlay): a BGR copy of `frame` with
/// each target's quadrilateral in drawOverlay's status colours and its id just above the
/// quadrilateral's top-left corner (inside, below it, near the frame's top), and one status line per target ("<id>: <status> conf .."), in the order
/// given (lines that do not fit the frame are left out). The saliency candidates (magenta dots)
/// only of the target `candidates_of` (0: none): each target has its own.
cv::Mat drawTargetsOverlay(const cv::Mat& frame, const std::vector<OverlayTarget>& targets,
                           int candidates_of);

/// The core's saliency map (CV_32F, any range) as mono8 scaled by its maximum and resized to
/// `frame_size` so that it lies over the image; empty if the map is empty.
cv::Mat saliencyToMono8(const cv::Mat& saliency, cv::Size frame_size);

/// ~debug/saliency, as the paper's figures show the global search: the saliency map S^c (grey,
/// scaled by its maximum, stretched to `frame_size`), the outlines of its binarised regions
/// (cyan), every candidate X_c as its box (yellow, numbered in the order the core found them),
/// the estimate (green) and, in cases 1 and 2 (the search went to a candidate), the candidate
/// nearest the estimate in magenta; a line names the integration case with θ*, τc and τ̄c.
/// Empty when the map is empty (global search off).
cv::Mat drawSaliency(const cv::Mat& saliency, const cv::Mat& binary, cv::Size frame_size,
                     const sht::TrackResult& result, int template_size, double tau_low,
                     double tau_high);

/// The local search region of a result in a frame of `frame_size`: the estimate's bounding box
/// widened by 3 σx and 3 σy on each side (where the particles' centres fall), clipped; empty
/// when it does not overlap the frame.
cv::Rect searchRegion(const sht::TrackResult& result, cv::Size frame_size,
                      const sht::Params& params);

/// Colour similarity of each superpixel to the colour template: the cosine L_h between the soft
/// HSV histogram of its mean colour (softHsvHistogram, histogram_sharpness) and `histogram`,
/// in [0, 1]. `labels` (CV_32S) index the superpixels of `bgr` (CV_8UC3); one value per label
/// 0 .. max label (0 for a label with no pixel).
std::vector<double> superpixelSimilarities(const cv::Mat& bgr, const cv::Mat& labels,
                                           const Eigen::VectorXf& histogram,
                                           const sht::Params& params);

/// True when drawSuperpixels draws for these inputs: a frame, a colour template of the
/// superpixel stage's length and a search region (searchRegion) that overlaps the frame.
bool canDrawSuperpixels(cv::Size frame_size, const sht::TrackResult& result,
                        const Eigen::VectorXf& histogram, const sht::Params& params);

/// ~debug/superpixels: a copy of the frame (BGR, its resolution), dimmed outside the search
/// region (searchRegion); inside it the SLIC superpixels, as the tracker makes them (CIELAB
/// SLIC, slic_iterations) and at its scale (about num_superpixels of them across the target's
/// box), filled by their similarity to the colour template (superpixelSimilarities; JET
/// colours from blue, the region's lowest, to red, its highest, both values in the legend),
/// their outlines, and the estimate in white. Empty unless canDrawSuperpixels.
cv::Mat drawSuperpixels(const cv::Mat& frame, const sht::TrackResult& result,
                        const Eigen::VectorXf& histogram, const sht::Params& params);

/// The superpixel segmentation image as BGR8 (grey images are expanded); empty if empty.
cv::Mat superpixelsToBgr8(const cv::Mat& segmentation);

}  // namespace sht_tracker
