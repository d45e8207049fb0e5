// The global search and the integration mechanism of Tracker::update (paper §III-IV), kept in a
// file of its own: the saliency candidates, their L2-RLS confidence θ*, and the three cases.
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "sht_tracker/tracker.hpp"
#include "sht_tracker/warp.hpp"
#include "stage_timer.hpp"

namespace sht {

using detail::StageTimer;

void Tracker::globalSearch(TrackResult* result, AffineState* centre,
                           AffineState* best_candidate, double* theta_star, bool* skip_local,
                           bool* candidate_mirrored) {
  const Params& p = active_;
  *candidate_mirrored = mirrored_;
  StageTimer t0;
  saliency_.computeFeatures(frame_.colour ? frame_.bgr : frame_.grey8, p);
  const std::vector<cv::Point2d> centres = saliency_.findCandidates(state_, frame_size_, p);
  for (const cv::Point2d& c : centres) {
    AffineState s = state_;  // candidate particles keep the last frame's shape
    s.cx = c.x;
    s.cy = c.y;
    result->candidates.push_back(clampToFrame(s));
  }
  t0.setIn(result, "saliency");
  // Breakdown (the runner reports "saliency", their sum with the candidate scoring).
  const SaliencyTimings& st = saliency_.timings();
  result->timings_ms["saliency_pyramid"] = st.pyramid;
  result->timings_ms["saliency_maps"] = st.resize + st.band_maps + st.colour;
  result->timings_ms["saliency_regions"] = st.weighted + st.regions;
  result->timings_ms["saliency_scoring"] = 0.0;
  result->cpu_timings_ms["saliency_scoring"] = 0.0;
  if (!result->candidates.empty()) {
    t0.restart();
    // A region's centroid marks its salient part (a face, say), rarely the box centre: each
    // candidate is also tried at candidate_samples − 1 positions drawn around it (σx, σy).
    std::vector<AffineState> tried;
    std::normal_distribution<double> normal(0.0, 1.0);
    auto addGroup = [&](const AffineState& c) {
      tried.push_back(c);
      for (int k = 1; k < p.candidate_samples; ++k) {
        AffineState s = c;
        s.cx += p.sigma_x * normal(rng_);
        s.cy += p.sigma_y * normal(rng_);
        tried.push_back(clampToFrame(s));
      }
    };
    // Coarse to fine (candidate_refine_top = k > 0, fewer patches with several regions): the
    // centroids alone are scored first and only the k best get the samples around them; the
    // others keep the confidence their centroid already has.
    struct Centroid {
      const AffineState* state;
      float confidence;
      bool mirrored;  // the orientation that gave `confidence`
    };
    std::vector<Centroid> centroids_only;
    const int num_candidates = static_cast<int>(result->candidates.size());
    if (p.candidate_refine_top > 0 && num_candidates > p.candidate_refine_top &&
        p.candidate_samples > 1) {
      Eigen::MatrixXf& centroid_patches = patches_;
      orientedPatches(result->candidates, mirrored_, &centroid_patches, &map_buffer_);
      L2RlsScores centroid_scores;
      model_.evaluate(centroid_patches, p, &centroid_scores);
      std::vector<bool> centroid_mirrored(static_cast<size_t>(num_candidates), mirrored_);
      if (p.use_mirror) {  // a centroid's score: the better of its two orientations
        Eigen::MatrixXf flipped = centroid_patches;
        mirrorPatches(flipped, p.template_size);
        L2RlsScores flipped_scores;
        model_.evaluate(flipped, p, &flipped_scores);
        for (int i = 0; i < num_candidates; ++i) {
          if (flipped_scores.confidence(i) > centroid_scores.confidence(i)) {
            centroid_scores.confidence(i) = flipped_scores.confidence(i);
            centroid_mirrored[static_cast<size_t>(i)] = !mirrored_;
          }
        }
      }
      std::vector<int> order(static_cast<size_t>(num_candidates));
      for (int i = 0; i < num_candidates; ++i) order[static_cast<size_t>(i)] = i;
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return centroid_scores.confidence(a) > centroid_scores.confidence(b);
      });
      for (int i = 0; i < num_candidates; ++i) {
        const int k = order[static_cast<size_t>(i)];
        const AffineState& c = result->candidates[static_cast<size_t>(k)];
        if (i < p.candidate_refine_top) {
          addGroup(c);
        } else {
          centroids_only.push_back(
              {&c, centroid_scores.confidence(k), centroid_mirrored[static_cast<size_t>(k)]});
        }
      }
    } else {
      for (const AffineState& c : result->candidates) addGroup(c);
    }
    // The local search's workspaces (it runs after, and refills them): no per-frame allocation.
    Eigen::MatrixXf& patches = patches_;
    const Eigen::Index n_tried = static_cast<Eigen::Index>(tried.size());
    orientedPatches(tried, mirrored_, &patches, &map_buffer_);
    if (p.use_mirror) {
      // use_mirror (params.hpp): the same patches flipped, in the columns after them; the
      // model scores both in one batch.
      patches.conservativeResize(Eigen::NoChange, 2 * n_tried);
      patches.rightCols(n_tried) = patches.leftCols(n_tried);
      mirrorPatches(patches.rightCols(n_tried), p.template_size);
    }
    L2RlsScores scores;
    model_.evaluate(patches, p, &scores);
    // The best of both orientations; a tie keeps the model's present one (the unflipped
    // columns come first).
    int best = 0;
    scores.confidence.maxCoeff(&best);
    *theta_star = scores.confidence(best);  // θ* of the integration mechanism
    *best_candidate = tried[static_cast<size_t>(best % n_tried)];
    if (best >= n_tried) *candidate_mirrored = !mirrored_;
    for (const Centroid& c : centroids_only) {  // after the groups: a tie keeps the group's patch
      if (c.confidence > *theta_star) {
        *theta_star = c.confidence;
        *best_candidate = *c.state;
        *candidate_mirrored = c.mirrored;
      }
    }
    t0.setIn(result, "saliency_scoring");
    result->timings_ms["saliency"] += result->timings_ms["saliency_scoring"];
    result->cpu_timings_ms["saliency"] += result->cpu_timings_ms["saliency_scoring"];
  }
  result->best_candidate_confidence = *theta_star;
  // The three cases, τc < τcw < τ̄c (paper §IV).
  if (*theta_star > p.tau_high) {
    result->search_case = SearchCase::kAcceptCandidate;
    *skip_local = true;
  } else if (*theta_star > p.tau_low) {
    result->search_case = SearchCase::kLocalAtCandidate;
    *centre = *best_candidate;
    // Gap in the paper: case 2 trusts a middling θ* enough to move the whole local search to
    // the candidate, which loses a target that is still where it was whenever a distractor
    // scores in (τc, τ̄c). With dual_local_search, a candidate farther than
    // dual_min_distance·(box width) from the last estimate gets a local search of its own AND
    // the last estimate gets one; the estimate with the higher L2-RLS confidence wins (the
    // local search in Tracker::update is then skipped). Near candidates move the search as in
    // the paper (both searches would cover the same ground).
    const double box_width = state_.scale * p.template_size;
    const double distance = std::hypot(best_candidate->cx - state_.cx, best_candidate->cy - state_.cy);
    if (p.dual_local_search && distance > p.dual_min_distance * box_width) {
      Eigen::VectorXf histogram;
      bool mirrored_at_candidate = *candidate_mirrored, mirrored_at_last = mirrored_;
      const AffineState at_candidate = clampToFrame(localSearch(
          *best_candidate, *candidate_mirrored, result, &histogram, &mirrored_at_candidate));
      const AffineState at_last = clampToFrame(
          localSearch(state_, mirrored_, result, &histogram, &mirrored_at_last));
      Eigen::MatrixXf pair(p.template_size * p.template_size, 2), one;
      orientedPatches({at_candidate}, mirrored_at_candidate, &one);
      pair.col(0) = one.col(0);
      orientedPatches({at_last}, mirrored_at_last, &one);
      pair.col(1) = one.col(0);
      L2RlsScores pair_scores;
      model_.evaluate(pair, p, &pair_scores);
      const bool candidate_wins = pair_scores.confidence(0) >= pair_scores.confidence(1);
      *best_candidate = candidate_wins ? at_candidate : at_last;
      *candidate_mirrored = candidate_wins ? mirrored_at_candidate : mirrored_at_last;
      if (!candidate_wins) {
        result->search_case = SearchCase::kLocalAtLast;
      }
      *skip_local = true;
    }
  } else {
    result->search_case = SearchCase::kLocalAtLast;
  }
}

}  // namespace sht
