// Plain data types shared by the stages of the tracker.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace sht {

/// Six-parameter affine state (paper §II): centre, rotation, scale, aspect ratio, skew.
/// The warp maps the canonical template grid (side T, centred at 0) into the image:
/// A = s·R(θ)·R(−φ)·diag(1, a)·R(φ), translation (cx, cy); box width = s·T, height = s·a·T.
struct AffineState {
  double cx = 0.0;
  double cy = 0.0;
  double rotation = 0.0;  ///< θ, radians
  double scale = 1.0;     ///< s = width / T
  double aspect = 1.0;    ///< a = height / width
  double skew = 0.0;      ///< φ, radians
};

/// Tracking status reported with every result.
enum class TrackStatus : int {
  kNoTarget = 0,       ///< not initialised (or stopped)
  kTracking = 1,       ///< confident
  kLowConfidence = 2,  ///< estimate published but doubtful
  kLost = 3,           ///< the model no longer explains the best particle: target lost
};

/// Which branch of the integration mechanism (paper §IV) produced the estimate.
enum class SearchCase : int {
  kLocalOnly = 0,         ///< global search off: local search around the last estimate
  kAcceptCandidate = 1,   ///< θ* > τ̄c: saliency candidate accepted, local search skipped
  kLocalAtCandidate = 2,  ///< τc < θ* < τ̄c: local search centred on the best candidate
  kLocalAtLast = 3,       ///< θ* < τc: local search centred on the last estimate
};

const char* toString(TrackStatus status);
const char* toString(SearchCase search_case);

/// The stages TrackResult::timings_ms and cpu_timings_ms time, in pipeline order (each is
/// absent or 0 on a frame it did not run).
inline constexpr const char* kStageNames[] = {"l2rls",      "saliency", "saliency_update",
                                              "superpixel", "refinement", "scale",
                                              "translation"};
/// The sub-steps of "saliency" (wall clock, in TrackResult::timings_ms only; "saliency" is their
/// sum): the 13 pyramid subbands; resize, subband maps, colour maps and normalisation; weighted
/// map, distance prior and regions; the L2-RLS scoring of the candidates.
inline constexpr const char* kSaliencySteps[] = {"saliency_pyramid", "saliency_maps",
                                                 "saliency_regions", "saliency_scoring"};

/// Result of Tracker::update (and of init, for frame 0).
struct TrackResult {
  bool ok = false;                 ///< false: input rejected, see error; state unchanged
  std::string error;               ///< why the input was rejected
  TrackStatus status = TrackStatus::kNoTarget;
  SearchCase search_case = SearchCase::kLocalOnly;
  AffineState state;               ///< the estimate
  std::array<cv::Point2d, 4> corners{};  ///< warped template corners: TL, TR, BR, BL
  cv::Rect2d box;                  ///< axis-aligned box: centre (cx, cy), size s·T × s·a·T
  double confidence = 0.0;         ///< calibrated L2-RLS confidence of the estimate, in [0, 1]
  double occlusion_ratio = 0.0;    ///< fraction of the estimate's pixels marked occluded
  double best_candidate_confidence = 0.0;  ///< θ* of the global search (0 if none)
  /// The translation filter's peak-to-sidelobe ratio this frame and its response at the
  /// estimate relative to the peak (use_translation_filter; 0 without it).
  double translation_psr = 0.0;
  double translation_response = 0.0;
  /// The PSR of the filter's own response, before the colour merge (translation_psr when the
  /// merge is off): the reported status follows this one.
  double filter_psr = 0.0;
  std::vector<AffineState> candidates;     ///< saliency candidates X_c of this frame
  bool saliency_weights_updated = false;
  /// True when part of the local search's particles were drawn around the last confident
  /// estimate because the previous frame was not confident (Params::recovery_share).
  bool recovery_search = false;
  /// True when the estimate matched the appearance model flipped left-right: the target has
  /// turned round since it was learnt (Params::use_mirror; always false without it).
  bool mirrored = false;
  /// Milliseconds per stage for this frame: the kStageNames above ("scale" is the scale
  /// filter and the aspect filter), the saliency sub-steps, and "total".
  std::map<std::string, double> timings_ms;
  /// The same stages (not the saliency sub-steps) in CPU time of the thread that ran them: the
  /// cost on one core, insensitive to other load on the machine. With Params::threads > 1 the
  /// parts of a stage run on the pool's other threads are not counted.
  std::map<std::string, double> cpu_timings_ms;
};

}  // namespace sht
