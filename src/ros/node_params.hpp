// The nodelet's own parameters (besides the core's, cfg/Tracker.cfg): their values, the checks
// that replace a bad one by its default, and the names that tell an unknown parameter. No node
// handles: unit-tested without a master.
#pragma once

#include <string>
#include <vector>

#include "diagnostics.hpp"
#include "frame_buffer.hpp"

namespace sht_tracker {

/// The private parameters the nodelet reads at start-up (README, "Parameters").
struct NodeParams {
  bool compressed = false;   ///< ~compressed: subscribe to <image>/compressed
  bool debug_images = true;  ///< ~debug_images: advertise the debug topics
  int debug_target = 1;      ///< ~debug_target: the target of ~debug/saliency, ~debug/superpixels
  int frame_buffer_size = 10;  ///< ~frame_buffer_size: frames kept for stamped inits
  /// ~frame_buffer_bytes: the same buffer's bound in message bytes (a double: rosparam integers
  /// are 32-bit, and a buffer of large frames may want more).
  double frame_buffer_bytes = double(FrameBuffer::kDefaultMaxBytes);
  int opencv_threads = 0;  ///< ~opencv_threads: 0 = no OpenCV pool, -1 = leave OpenCV's setting
  DiagnosticThresholds thresholds;  ///< ~diagnostics_*
};

/// Replaces every out-of-range value by its default; one message per replacement (naming the
/// parameter, its range and the value used), empty when all are valid. Bad diagnostics
/// thresholds put all of them back to their defaults.
std::vector<std::string> validateNodeParams(NodeParams* params);

/// The names of the nodelet's own private parameters.
const std::vector<std::string>& nodeParamNames();

/// The parameters among `names` (fully resolved) directly below `ns` that are neither the
/// nodelet's nor in sht::paramTable(); sub-namespaces belong to others.
std::vector<std::string> unknownParams(const std::vector<std::string>& names,
                                       const std::string& ns);

/// "a; b; c" (the problems of a validate() call in one line).
std::string joinProblems(const std::vector<std::string>& problems);
/// "1, 2, 3", or "none".
std::string joinIds(const std::vector<int>& ids);

}  // namespace sht_tracker
