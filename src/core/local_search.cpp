// The local search of Tracker::update (paper §V): particles around the search's centre, scored
// by the L2-RLS model (eq. 2), re-ranked with the superpixels (eq. condce), then refined as a
// linear combination of the best (§V-C).
#include <algorithm>
#include <cmath>
#include <numeric>

#include "sht_tracker/particle_filter.hpp"
#include "sht_tracker/refinement.hpp"
#include "sht_tracker/warp.hpp"
#include "stage_timer.hpp"
#include "tracker_impl.hpp"

namespace sht {
namespace {

using detail::StageTimer;

// Indices of the `count` smallest values, smallest first (ties by index: deterministic).
std::vector<int> smallestIndices(const Eigen::VectorXf& values, int count) {
  std::vector<int> idx(static_cast<size_t>(values.size()));
  std::iota(idx.begin(), idx.end(), 0);
  count = std::min<int>(count, static_cast<int>(idx.size()));
  std::partial_sort(idx.begin(), idx.begin() + count, idx.end(), [&](int a, int b) {
    return values(a) < values(b) || (values(a) == values(b) && a < b);
  });
  idx.resize(static_cast<size_t>(count));
  return idx;
}

// The least-squares system of eq. (refin): the candidates' patches minus the mean and the
// dictionary, on every pixel, or with refine_mask_occlusion on those that no candidate's square
// templates mark occluded (|e| ≥ τ_occ); all again if fewer than a quarter would remain (the fit
// would rest on too few pixels).
struct RefinementSystem {
  Eigen::MatrixXd m;
  Eigen::MatrixXd dict;
};
RefinementSystem refinementSystem(const Eigen::MatrixXf& cand, const L2RlsModel& model,
                                  const Params& p) {
  std::vector<int> rows;
  if (p.refine_mask_occlusion) {
    L2RlsScores cs;
    Eigen::MatrixXf occ;
    model.evaluate(cand, p, &cs, &occ);
    rows = unoccludedRows(occ, p.occlusion_threshold, static_cast<int>(cand.rows()) / 4);
  }
  const int d = rows.empty() ? static_cast<int>(cand.rows()) : static_cast<int>(rows.size());
  const int nl = static_cast<int>(cand.cols());
  RefinementSystem sys{Eigen::MatrixXd(d, nl), Eigen::MatrixXd(d, model.basis().cols())};
  for (int r = 0; r < d; ++r) {
    const int src = rows.empty() ? r : rows[static_cast<size_t>(r)];
    for (int i = 0; i < nl; ++i) sys.m(r, i) = cand(src, i) - model.mean()(src);
    sys.dict.row(r) = model.basis().row(src).cast<double>();
  }
  return sys;
}

}  // namespace

// Particles stay around the last estimate (local_keep_last_share) only while that estimate was
// confident: after a low-confidence or lost frame it is most likely not on the target (it left
// the frame or was hidden), and holding particles there delays re-acquisition at the candidate
// (test_occlusion: a target leaving a crop window, IoU after its return 0.27 without this gate).
// After an unconfident frame, recovery_share of the particles go back to the last confident
// estimate instead.
detail::LocalEstimate Tracker::Impl::searchLocally(const detail::SearchPlan& plan,
                                                   TrackResult* result) {
  const Params& p = active_;
  const bool at_candidate = plan.search_case == SearchCase::kLocalAtCandidate;
  const AffineState* other = nullptr;
  double share = 0.0;
  if (at_candidate && last_status_ == TrackStatus::kTracking) {
    other = &plan.at_peak;
    share = p.local_keep_last_share;
  } else if (last_status_ != TrackStatus::kTracking && p.recovery_share > 0.0 &&
             frames_since_confident_ <= p.recovery_frames) {
    other = &last_confident_;
    share = p.recovery_share;
    result->recovery_search = !plan.skip_local;
  }
  // Case (i), or a dual search: the candidate (or the dual search's winner) in its orientation.
  if (plan.skip_local) return {plan.best_candidate, plan.candidate_mirrored, {}};
  // Only case (ii) centres a cloud on a (possibly mirrored) candidate.
  return localSearch(plan.centre, at_candidate ? plan.candidate_mirrored : mirrored_,
                     plan.verdict, result, other, share);
}

detail::LocalEstimate Tracker::Impl::localSearch(const AffineState& centre, bool centre_mirrored,
                                                 const detail::FilterVerdict& verdict,
                                                 TrackResult* result,
                                                 const AffineState* also_around, double share) {
  const Params& p = active_;
  StageTimer t0;
  const detail::ParticleCloud cloud = drawCloud(centre, also_around, share);
  sampleCloud(cloud, centre_mirrored);
  const Eigen::VectorXf cost = particleCosts(cloud, also_around != nullptr, verdict);
  t0.addTo(result, "l2rls");
  detail::Ranking ranking = rankParticles(cloud, cost, result);
  const int best = ranking.order[0];
  detail::LocalEstimate estimate;
  estimate.state = cloud.particles[static_cast<size_t>(best)];
  estimate.mirrored = cloud.origin[static_cast<size_t>(best)] == 0 ? centre_mirrored : mirrored_;
  if (p.use_refinement && model_.basis().cols() > 0 && p.num_refine > 1 &&
      ranking.order.size() > 1) {
    t0.restart();
    estimate.state = refine(cloud, cost, ranking, estimate.mirrored, verdict, estimate.state);
    t0.addTo(result, "refinement");
  }
  estimate.histogram = std::move(ranking.best_histogram);
  return estimate;
}

// With `also_around`, the share `share` of the particles is drawn around it:
//  - case (ii) of §IV moves the search to a saliency candidate whose θ* passed τc; with one
//    threshold set for every sequence θ* > τc also happens on a wrong region, and the paper's
//    local search would then never return. With local_keep_last_share of the particles around
//    the last estimate, the candidate wins only if its particles score better;
//  - after an unconfident frame, recovery_share of them go back to the last confident estimate.
detail::ParticleCloud Tracker::Impl::drawCloud(const AffineState& centre,
                                               const AffineState* also_around, double share) {
  const Params& p = active_;
  detail::ParticleCloud cloud;
  cloud.particles = also_around
                        ? drawParticlesAround(centre, *also_around, share, p, &rng_, &cloud.origin)
                        : drawParticles(centre, p, &rng_);
  cloud.origin.resize(cloud.particles.size(), 0);
  cloud.drawn_around.assign(cloud.particles.size(), &centre);
  for (size_t i = 0; i < cloud.particles.size(); ++i) {
    if (cloud.origin[i] == 1) cloud.drawn_around[i] = also_around;
  }
  for (AffineState& s : cloud.particles) s = clampToFrame(s);
  return cloud;
}

// Each cloud in its orientation: around the centre centre_mirrored, around the second one the
// model's present one (they differ only when a mirrored candidate moved the search).
void Tracker::Impl::sampleCloud(const detail::ParticleCloud& cloud, bool centre_mirrored) {
  samplePatches(frame_->grey, cloud.particles, active_.template_size, &patches_, &map_buffer_,
                pool());
  for (size_t i = 0; i < cloud.particles.size(); ++i) {
    if (cloud.origin[i] == 0 ? centre_mirrored : mirrored_) {
      mirrorPatch(patches_.col(static_cast<Eigen::Index>(i)), active_.template_size);
    }
  }
}

// The particles' costs, in float (StateCost::ranked). With a second cloud, the particles drawn
// around the search's centre pay the jump penalty.
Eigen::VectorXf Tracker::Impl::particleCosts(const detail::ParticleCloud& cloud, bool two_clouds,
                                             const detail::FilterVerdict& verdict) const {
  const size_t n = cloud.particles.size();
  L2RlsScores scores;
  model_.evaluate(patches_, active_, &scores, nullptr, pool());
  Eigen::VectorXf cost(static_cast<int>(n));
  for (size_t i = 0; i < n; ++i) {
    const bool penalised = two_clouds && cloud.origin[i] != 1;
    cost(static_cast<int>(i)) = stateCost(cloud.particles[i], scores.error(static_cast<int>(i)),
                                          *cloud.drawn_around[i], verdict, penalised)
                                    .ranked();
  }
  return cost;
}

// MAP of paper eq. (2), likelihood times transition prior, as a cost to minimise; plus, with
// use_translation_filter, what a state's centre costs when the filter of target against
// surroundings does not answer it, and the jump penalty (params.def, jump_penalty): the
// distance from the last estimate beyond the free distance, in box widths (in case (ii) the
// penalised cloud is drawn around the candidate; after an unconfident frame, around the last
// estimate itself).
detail::StateCost Tracker::Impl::stateCost(const AffineState& s, double error,
                                           const AffineState& drawn_around,
                                           const detail::FilterVerdict& verdict,
                                           bool penalised) const {
  const Params& p = active_;
  detail::StateCost c;
  c.map = error / p.likelihood_scale +
          p.motion_prior_weight * transitionCost(s, drawn_around, p);
  c.filter = translationCost(s, verdict);  // 0 unless the verdict is sure
  if (penalised && p.jump_penalty > 0.0) {
    const double width = state_.scale * p.template_size;
    const double d = std::hypot(s.cx - state_.cx, s.cy - state_.cy) / width;
    const double capped = p.jump_max_distance > 0.0 ? std::min(d, p.jump_max_distance) : d;
    c.jump = p.jump_penalty * std::max(0.0, capped - p.jump_free_distance);
  }
  return c;
}

// Rank by the MAP cost; with superpixel matching, re-rank the Ns best by the joint likelihood.
detail::Ranking Tracker::Impl::rankParticles(const detail::ParticleCloud& cloud,
                                             const Eigen::VectorXf& cost,
                                             TrackResult* result) {
  const Params& p = active_;
  detail::Ranking ranking;
  if (!p.use_superpixel_matching || !matcher_.initialised()) {
    ranking.order = smallestIndices(cost, std::max(p.num_refine, 1));
    ranking.likelihood.resize(static_cast<int>(ranking.order.size()));
    for (size_t i = 0; i < ranking.order.size(); ++i) {
      ranking.likelihood(static_cast<int>(i)) =
          std::exp(cost(ranking.order[0]) - cost(ranking.order[i]));
    }
    return ranking;
  }
  StageTimer t0;
  const std::vector<int> order = smallestIndices(cost, p.num_superpixel_candidates);
  const int n = static_cast<int>(order.size());
  std::vector<AffineState> chosen;
  Eigen::VectorXf e1(n);
  // The transition prior of the chosen, needed only when it multiplies the joint likelihood.
  Eigen::VectorXf prior = Eigen::VectorXf::Zero(n);
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(order[static_cast<size_t>(i)]);
    chosen.push_back(cloud.particles[k]);
    if (p.joint_motion_prior) {
      prior(i) = static_cast<float>(
          p.motion_prior_weight * transitionCost(cloud.particles[k], *cloud.drawn_around[k], p));
    }
    // e_v1: the L2-RLS error alone when the prior multiplies the joint likelihood below.
    e1(i) = cost(static_cast<int>(k)) - prior(i);
  }
  Eigen::MatrixXf histograms;
  Eigen::VectorXf e2;
  matcher_.score(frame_->bgr, chosen, p, &histograms, &e2, pool());
  Eigen::VectorXf joint = jointLikelihood(e1, e2, p.appearance_weight);
  if (p.joint_motion_prior) {
    // MAP of eq. (2) with the joint likelihood of eq. (condce): p(y|x)·p(x|x_{t−1}). Inside e_v1
    // the prior would be range-normalised with it and lose its scale; the colour cue, which
    // ranks near-by candidates only weakly, then pulls the estimate away step by step.
    joint = (joint.array() * (-prior.array()).exp()).matrix();
  }
  const std::vector<int> by_joint = smallestIndices(-joint, n);  // decreasing joint likelihood
  ranking.likelihood.resize(n);
  for (int i = 0; i < n; ++i) {
    ranking.order.push_back(order[static_cast<size_t>(by_joint[static_cast<size_t>(i)])]);
    ranking.likelihood(i) = joint(by_joint[static_cast<size_t>(i)]);
  }
  ranking.best_histogram = histograms.col(by_joint[0]);
  t0.addTo(result, "superpixel");
  return ranking;
}

// Paper eq. (refin) on the Nl best drawn around the same centre as the best (a combination of
// states from two clouds would land between them, on neither). With refine_guard the
// combination is kept only if its own MAP cost is no worse than the best particle's.
AffineState Tracker::Impl::refine(const detail::ParticleCloud& cloud, const Eigen::VectorXf& cost,
                                  const detail::Ranking& ranking, bool mirrored,
                                  const detail::FilterVerdict& verdict,
                                  AffineState estimate) const {
  const Params& p = active_;
  const std::vector<int>& order = ranking.order;
  const int best_origin = cloud.origin[static_cast<size_t>(order[0])];
  std::vector<int> pick;  // positions in `order`
  for (size_t i = 0; i < order.size() && static_cast<int>(pick.size()) < p.num_refine; ++i) {
    if (cloud.origin[static_cast<size_t>(order[i])] == best_origin) {
      pick.push_back(static_cast<int>(i));
    }
  }
  const int nl = static_cast<int>(pick.size());
  Eigen::MatrixXf cand(patches_.rows(), nl);
  std::vector<AffineState> states;
  Eigen::VectorXd alpha0(nl);
  for (int i = 0; i < nl; ++i) {
    const int o = order[static_cast<size_t>(pick[static_cast<size_t>(i)])];
    cand.col(i) = patches_.col(o);
    states.push_back(cloud.particles[static_cast<size_t>(o)]);
    alpha0(i) =
        std::max(1e-12, static_cast<double>(ranking.likelihood(pick[static_cast<size_t>(i)])));
  }
  const RefinementSystem sys = refinementSystem(cand, model_, p);
  const RefinementResult refined = refineCombination(sys.m, sys.dict, alpha0, p);
  if (!refined.alpha.allFinite() || !(refined.alpha.sum() > 0.5)) return estimate;
  const AffineState combined = clampToFrame(combineStates(states, refined.alpha));
  if (p.refine_guard) {
    // The combined state's own patch, by the particles' cost without the jump penalty: a
    // combination from the penalised cloud passes a little more easily (measured against the
    // guard with it: docs/ACCURACY.md#refine_guard).
    const L2RlsScores s = scoreState(combined, mirrored);
    const detail::StateCost c =
        stateCost(combined, s.error(0), *cloud.drawn_around[static_cast<size_t>(order[0])],
                  verdict, /*penalised=*/false);
    if (!(c.total() <= cost(order[0]))) return estimate;
  }
  return combined;
}

}  // namespace sht
