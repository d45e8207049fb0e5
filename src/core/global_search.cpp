// The global search and the integration mechanism of Tracker::update (paper §III-IV), kept in a
// file of its own: the saliency candidates, their L2-RLS confidence θ*, and the three cases.
#include <chrono>
#include <random>

#include "sht_tracker/tracker.hpp"
#include "sht_tracker/warp.hpp"

namespace sht {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

void Tracker::globalSearch(TrackResult* result, AffineState* centre,
                           AffineState* best_candidate, double* theta_star, bool* skip_local) {
  const Params& p = active_;
  auto t0 = Clock::now();
  saliency_.computeFeatures(colour_ ? bgr_ : grey8_, p);
  const std::vector<cv::Point2d> centres = saliency_.findCandidates(state_, frame_size_, p);
  for (const cv::Point2d& c : centres) {
    AffineState s = state_;  // candidate particles keep the last frame's shape
    s.cx = c.x;
    s.cy = c.y;
    result->candidates.push_back(clampToFrame(s));
  }
  result->timings_ms["saliency"] = msSince(t0);
  if (!result->candidates.empty()) {
    t0 = Clock::now();
    // A region's centroid marks its salient part (a face, say), rarely the box centre: each
    // candidate is also tried at candidate_samples − 1 positions drawn around it (σx, σy).
    std::vector<AffineState> tried;
    std::normal_distribution<double> normal(0.0, 1.0);
    for (const AffineState& c : result->candidates) {
      tried.push_back(c);
      for (int k = 1; k < p.candidate_samples; ++k) {
        AffineState s = c;
        s.cx += p.sigma_x * normal(rng_);
        s.cy += p.sigma_y * normal(rng_);
        tried.push_back(clampToFrame(s));
      }
    }
    Eigen::MatrixXf patches;
    samplePatches(grey_, tried, p.template_size, &patches);
    L2RlsScores scores;
    model_.evaluate(patches, p, &scores);
    int best = 0;
    scores.confidence.maxCoeff(&best);
    *theta_star = scores.confidence(best);  // θ* of the integration mechanism
    *best_candidate = tried[static_cast<size_t>(best)];
    result->timings_ms["saliency"] += msSince(t0);
  }
  result->best_candidate_confidence = *theta_star;
  // The three cases, τc < τcw < τ̄c (paper §IV).
  if (*theta_star > p.tau_high) {
    result->search_case = SearchCase::kAcceptCandidate;
    *skip_local = true;
  } else if (*theta_star > p.tau_low) {
    result->search_case = SearchCase::kLocalAtCandidate;
    *centre = *best_candidate;
  } else {
    result->search_case = SearchCase::kLocalAtLast;
  }
}

}  // namespace sht
