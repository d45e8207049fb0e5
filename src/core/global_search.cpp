// The global search and the integration mechanism of Tracker::update (paper §III-IV): the
// saliency candidates, their L2-RLS confidence θ*, and the three cases.
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "sht_tracker/warp.hpp"
#include "stage_timer.hpp"
#include "tracker_impl.hpp"

namespace sht {

using detail::StageTimer;

void Tracker::Impl::globalSearch(detail::SearchPlan* plan, TrackResult* result) {
  StageTimer t0;
  const std::vector<AffineState> candidates = findCandidates(result);
  t0.setIn(result, "saliency");
  // Breakdown (the runner reports "saliency", their sum with the candidate scoring).
  const SaliencyTimings& st = saliency_.timings();
  result->timings_ms["saliency_pyramid"] = st.pyramid;
  result->timings_ms["saliency_maps"] = st.resize + st.band_maps + st.colour;
  result->timings_ms["saliency_regions"] = st.weighted + st.regions;
  result->timings_ms["saliency_scoring"] = 0.0;
  result->cpu_timings_ms["saliency_scoring"] = 0.0;
  detail::CandidateScore best;
  best.state = state_;
  best.mirrored = mirrored_;
  if (!candidates.empty()) {
    t0.restart();
    best = scoreCandidates(candidates);
    t0.setIn(result, "saliency_scoring");
    result->timings_ms["saliency"] += result->timings_ms["saliency_scoring"];
    result->cpu_timings_ms["saliency"] += result->cpu_timings_ms["saliency_scoring"];
  }
  integrate(best, plan, result);
}

// The salient regions' centres X_c (paper §III) at the last frame's shape, clamped to the frame.
std::vector<AffineState> Tracker::Impl::findCandidates(TrackResult* result) {
  const Params& p = active_;
  if (shared_maps_ && shared_maps_->side() == p.saliency_size) {
    saliency_.borrowFeatures(shared_maps_);  // a MultiTracker computed them for every target
  } else {
    saliency_.computeFeatures(frame_->colour ? frame_->bgr : frame_->grey8, p, pool());
  }
  for (const cv::Point2d& c : saliency_.findCandidates(state_, frame_size_, p)) {
    AffineState s = state_;
    s.cx = c.x;
    s.cy = c.y;
    result->candidates.push_back(clampToFrame(s));
  }
  return result->candidates;
}

// Coarse to fine (candidate_refine_top = k > 0, with more than k regions): the centroids alone
// are scored first, in both orientations with use_mirror; the k best, best first, are to be
// sampled around, the others keep their centroid's confidence.
detail::CoarseCandidates Tracker::Impl::rankCentroids(const std::vector<AffineState>& candidates) {
  const Params& p = active_;
  const int n = static_cast<int>(candidates.size());
  orientedPatches(candidates, mirrored_, &patches_, &map_buffer_);
  L2RlsScores scores;
  model_.evaluate(patches_, p, &scores, nullptr, pool());
  std::vector<bool> mirrored(static_cast<size_t>(n), mirrored_);
  if (p.use_mirror) {  // a centroid's score: the better of its two orientations
    Eigen::MatrixXf flipped = patches_;
    mirrorPatches(flipped, p.template_size);
    L2RlsScores flipped_scores;
    model_.evaluate(flipped, p, &flipped_scores, nullptr, pool());
    for (int i = 0; i < n; ++i) {
      if (flipped_scores.confidence(i) > scores.confidence(i)) {
        scores.confidence(i) = flipped_scores.confidence(i);
        mirrored[static_cast<size_t>(i)] = !mirrored_;
      }
    }
  }
  std::vector<int> order(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return scores.confidence(a) > scores.confidence(b);
  });
  detail::CoarseCandidates coarse;
  for (int i = 0; i < n; ++i) {
    const int k = order[static_cast<size_t>(i)];
    const AffineState& c = candidates[static_cast<size_t>(k)];
    if (i < p.candidate_refine_top) {
      coarse.to_sample.push_back(c);
    } else {
      coarse.settled.push_back({c, scores.confidence(k), mirrored[static_cast<size_t>(k)]});
    }
  }
  return coarse;
}

// The candidate of highest L2-RLS confidence. A region's centroid marks its salient part (a
// face, say), rarely the box centre: each candidate is also tried at candidate_samples − 1
// positions drawn around it (σx, σy). With use_mirror every patch is scored both ways.
detail::CandidateScore Tracker::Impl::scoreCandidates(const std::vector<AffineState>& candidates) {
  const Params& p = active_;
  detail::CoarseCandidates coarse;
  if (p.candidate_refine_top > 0 && static_cast<int>(candidates.size()) > p.candidate_refine_top &&
      p.candidate_samples > 1) {
    coarse = rankCentroids(candidates);
  } else {
    coarse.to_sample = candidates;
  }
  std::vector<AffineState> tried;
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const AffineState& c : coarse.to_sample) {
    tried.push_back(c);
    for (int k = 1; k < p.candidate_samples; ++k) {
      AffineState s = c;
      s.cx += p.sigma_x * normal(rng_);
      s.cy += p.sigma_y * normal(rng_);
      tried.push_back(clampToFrame(s));
    }
  }
  // The local search's workspaces (it runs after, and refills them): no per-frame allocation.
  const Eigen::Index n_tried = static_cast<Eigen::Index>(tried.size());
  orientedPatches(tried, mirrored_, &patches_, &map_buffer_);
  if (p.use_mirror) {  // the same patches flipped, in the columns after them: one batch
    patches_.conservativeResize(Eigen::NoChange, 2 * n_tried);
    patches_.rightCols(n_tried) = patches_.leftCols(n_tried);
    mirrorPatches(patches_.rightCols(n_tried), p.template_size);
  }
  L2RlsScores scores;
  model_.evaluate(patches_, p, &scores, nullptr, pool());
  // The best of both orientations; a tie keeps the model's present one (unflipped come first).
  int best_index = 0;
  scores.confidence.maxCoeff(&best_index);
  detail::CandidateScore best;
  best.theta_star = scores.confidence(best_index);
  best.state = tried[static_cast<size_t>(best_index % n_tried)];
  best.mirrored = best_index >= n_tried ? !mirrored_ : mirrored_;
  for (const detail::CandidateScore& c : coarse.settled) {  // a tie keeps the sampled one
    if (c.theta_star > best.theta_star) best = c;
  }
  return best;
}

// The three cases, τc < τcw < τ̄c (paper §IV).
void Tracker::Impl::integrate(const detail::CandidateScore& best, detail::SearchPlan* plan,
                              TrackResult* result) {
  const Params& p = active_;
  plan->theta_star = best.theta_star;
  plan->best_candidate = best.state;
  plan->candidate_mirrored = best.mirrored;
  result->best_candidate_confidence = best.theta_star;
  if (best.theta_star > p.tau_high) {
    plan->search_case = SearchCase::kAcceptCandidate;
    plan->skip_local = true;
    return;
  }
  if (!(best.theta_star > p.tau_low)) {
    plan->search_case = SearchCase::kLocalAtLast;
    return;
  }
  plan->search_case = SearchCase::kLocalAtCandidate;
  plan->centre = best.state;
  // Gap in the paper: case 2 trusts a middling θ* enough to move the whole local search to the
  // candidate, which loses a target that is still where it was whenever a distractor scores in
  // (τc, τ̄c). With dual_local_search, a candidate farther than dual_min_distance·(box width)
  // from the last estimate gets a local search of its own AND the last estimate gets one; the
  // one of higher L2-RLS confidence wins (no further local search). Near candidates move the
  // search as in the paper (both searches would cover the same ground).
  const double box_width = state_.scale * p.template_size;
  const double distance = std::hypot(best.state.cx - state_.cx, best.state.cy - state_.cy);
  if (p.dual_local_search && distance > p.dual_min_distance * box_width) {
    const detail::DualOutcome dual = dualSearch(*plan, result);
    plan->best_candidate = dual.winner.state;
    plan->candidate_mirrored = dual.winner.mirrored;
    if (!dual.candidate_won) plan->search_case = SearchCase::kLocalAtLast;
    plan->skip_local = true;
  }
}

// A local search at the candidate and one at the last estimate; the one whose estimate the
// model scores higher wins (a tie: the candidate). Their particles are scored with the plan's
// verdict, the previous frame's: this frame's filter answers beside the global search.
detail::DualOutcome Tracker::Impl::dualSearch(const detail::SearchPlan& plan,
                                                TrackResult* result) {
  detail::LocalEstimate at_candidate =
      localSearch(plan.best_candidate, plan.candidate_mirrored, plan.verdict, result);
  detail::LocalEstimate at_last = localSearch(state_, mirrored_, plan.verdict, result);
  at_candidate.state = clampToFrame(at_candidate.state);
  at_last.state = clampToFrame(at_last.state);
  Eigen::MatrixXf pair(active_.template_size * active_.template_size, 2), one;
  orientedPatches({at_candidate.state}, at_candidate.mirrored, &one);
  pair.col(0) = one.col(0);
  orientedPatches({at_last.state}, at_last.mirrored, &one);
  pair.col(1) = one.col(0);
  L2RlsScores pair_scores;
  model_.evaluate(pair, active_, &pair_scores);
  const bool candidate_won = pair_scores.confidence(0) >= pair_scores.confidence(1);
  return {candidate_won ? at_candidate : at_last, candidate_won};
}

}  // namespace sht
