// The nodelet's debug images (~debug/overlay, ~debug/saliency, ~debug/superpixels) of one frame,
// drawn after its answer is published: planDebugImages copies what they are drawn from while the
// worker still owns the tracker and says which images will be made (the answer's
// debug_published bits); drawDebugImages draws them, on any thread. No node handles.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "frame_buffer.hpp"
#include "overlay.hpp"
#include "tracking_session.hpp"

namespace sht_tracker {

/// The debug topics that have subscribers.
struct DebugWanted {
  bool overlay = false, saliency = false, superpixels = false;
  bool any() const { return overlay || saliency || superpixels; }
};

/// What one frame's debug images are drawn from (copies: the models may update meanwhile).
struct DebugPlan {
  BufferedFrame frame;  ///< keeps the message alive (the image may point into it)
  cv::Mat image;
  bool overlay = false, saliency = false, superpixels = false;  ///< the images to draw
  std::vector<OverlayTarget> targets;  ///< every answer, for the overlay
  int candidates_of = 0;               ///< the overlay's candidates: ~debug_target's
  sht::TrackResult result;             ///< ~debug_target's answer (saliency, superpixels)
  cv::Mat saliency_map, binary_map;
  Eigen::VectorXf histogram;  ///< ~debug_target's colour template
  sht::Params params;         ///< ~debug_target's
  /// Why there is no saliency or superpixel image although wanted: ~debug_target is not
  /// tracked (true), or its maps belong to an earlier frame (false, nothing to say).
  bool target_missing = false;
  int debug_index = -1;       ///< ~debug_target's position in the outcome's answers (-1: none)
};

/// The plan for `outcome` given the subscribers, ~debug_target and its tracker (null: none)
/// with its colour template `histogram` as read before the answer. The overlay needs a
/// readable frame; saliency and superpixels need an answer of ~debug_target updated on this
/// frame, and then exactly the inputs with which their drawings are not empty.
DebugPlan planDebugImages(const DebugWanted& wanted, const BufferedFrame& frame,
                          const FrameOutcome& outcome, int debug_target, const sht::Tracker* t,
                          const std::vector<float>& histogram);

/// The TrackedObject.debug_published bits of target `index` of the outcome.
uint8_t debugBits(const DebugPlan& plan, int index);

/// The images of a plan (empty for those not planned), bgr8 at the frame's size.
struct DebugImages {
  cv::Mat overlay, saliency, superpixels;
};
DebugImages drawDebugImages(const DebugPlan& plan);

}  // namespace sht_tracker
