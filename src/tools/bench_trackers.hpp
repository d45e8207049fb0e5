// The trackers sht_bench compares, behind one init/update interface.
//
// Boxes here are 0-based pixel coordinates (top-left x, y, width, height); sht_bench converts
// from and to OTB's 1-based ground truth at its boundary, the same way for every tracker.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sht_tracker/params.hpp"

namespace sht {
namespace bench {

/// One decoded frame. `raw` is the image as stored (IMREAD_UNCHANGED, what sht_track feeds SHT);
/// `bgr` is its 8-bit 3-channel version (what OpenCV's trackers expect; shares `raw` when the
/// file already is BGR).
struct Frame {
  cv::Mat raw;
  cv::Mat bgr;
};

/// Which implementation an entry runs.
enum class TrackerKind {
  kSht,         ///< sht::Tracker with the entry's Params
  kCsrt,        ///< cv::TrackerCSRT, default parameters
  kKcf,         ///< cv::TrackerKCF, default parameters (detect_thresh 0.5)
  kKcfNoLoss,   ///< cv::TrackerKCF with detect_thresh = lowest float: never reports loss
  kMil,         ///< cv::TrackerMIL (video module), default parameters
  kMosse,       ///< cv::legacy::TrackerMOSSE
  kMedianFlow,  ///< cv::legacy::TrackerMedianFlow
};

/// One tracker entry of a benchmark run.
struct TrackerSpec {
  std::string name;  ///< label in the report, plots and file names
  TrackerKind kind = TrackerKind::kSht;
  Params params;            ///< SHT only
  std::string params_file;  ///< SHT only: the YAML file the params came from ("" = defaults)
  std::string description;  ///< one line for the report's tracker list
};

/// Built-in entry names, in report order: SHT, CSRT, KCF, KCF-noloss, MIL, MOSSE, MedianFlow.
const std::vector<std::string>& builtinTrackerNames();
/// The built-in entry called `name` (case-sensitive); false and *error naming the choices.
bool builtinTracker(const std::string& name, TrackerSpec* spec, std::string* error);

/// A tracker under test. Implementations do no timing and no I/O; the caller times init() and
/// update() alone, identically for every tracker.
class BenchTracker {
 public:
  virtual ~BenchTracker() = default;
  /// Starts on `frame` at `box` (0-based). False and *error when the tracker refuses.
  virtual bool init(const Frame& frame, const cv::Rect2d& box, std::string* error) = 0;
  /// Tracks one frame. `*box` holds the previous box on entry and the tracker's box on return.
  /// Returns false when the tracker reports the target lost (OpenCV: update() returned false,
  /// leaving the box as it was; SHT: status kLost or a rejected frame); *box is still recorded.
  /// OpenCV exceptions are caught and count as loss with the box kept.
  virtual bool update(const Frame& frame, cv::Rect2d* box) = 0;
  /// Whether the last init() or update() reported "tracking": SHT status kTracking (low
  /// confidence and lost are not), OpenCV the call's success. Scored against the overlap by
  /// sht::scoreStatus (false tracking, missed).
  bool reportedTracking() const { return tracking_; }
  /// Per-stage milliseconds of the last update (SHT only; empty for the others).
  virtual const std::map<std::string, double>& stageTimes() const;
  /// Message of the last caught exception ("" if none).
  const std::string& lastError() const { return last_error_; }

 protected:
  std::string last_error_;
  bool tracking_ = false;
};

/// Creates a fresh tracker for `spec`.
std::unique_ptr<BenchTracker> createTracker(const TrackerSpec& spec);

}  // namespace bench
}  // namespace sht
