// Every parameter of the SHT tracker, with the paper's defaults, a name table for
// command lines / YAML / dynamic_reconfigure, and validation that names the value and its limit.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace sht {

/// How superpixel HSV matching segments the Ns candidate patches.
enum class SuperpixelMode : int {
  kPerPatch = 0,  ///< SLIC on each candidate's warped colour patch (the paper's way).
  kUnion = 1,     ///< SLIC once on the (resized) union of the candidates, then intersect.
};

/// All tunable values. One instance serves every sequence: no per-sequence tuning.
struct Params {
  // ---- particle filter (paper §II, IVT motion model) --------------------------------------
  int num_particles = 600;        ///< particles drawn around the centre each frame
  int template_size = 32;         ///< side of the canonical template grid (even: 2x2 square templates)
  double sigma_x = 8.0;           ///< random-walk std. dev. of cx, pixels (IVT: 4; 8 measured better)
  double sigma_y = 8.0;           ///< random-walk std. dev. of cy, pixels
  double sigma_rotation = 0.02;   ///< std. dev. of θ, radians
  /// std. dev. of log(s) (relative scale change); while the scale filter is on
  /// (use_scale_filter) scale_filter_sigma_scale takes its place.
  double sigma_scale = 0.02;
  double sigma_aspect = 0.005;    ///< std. dev. of log(a) (relative aspect change)
  double sigma_skew = 0.001;      ///< std. dev. of φ, radians
  int seed = 1;                   ///< seed of the particle generator (same seed, same output)
  /// Weight of the transition prior p(x_t|x_{t−1}) in the MAP of paper eq. (2): particles are
  /// ranked by error/σ_L + w·½Σ((x − x_{t−1})/σ)². 0 ranks by the likelihood alone.
  /// 0.195 with the full SHT (set with tau_low, see there); 0.15 before, which
  /// config/l2rls_only.yaml and config/global_search_only.yaml keep.
  double motion_prior_weight = 0.195;
  /// Share of the particles drawn around the last estimate when the global search centres the
  /// local search on a saliency candidate (case (ii) of §IV); 0 = all around the candidate, as
  /// the paper. Gap: the paper's thresholds were tuned per sequence; with one set, a wrong
  /// candidate can pass τc and the local search would never come back.
  /// 0.5 measured (2 seeds, full SHT with the 16 px / 1 iteration superpixels): 7-sequence mean
  /// IoU 0.533 -> 0.585, centre error 21.1 -> 14.5 px (Girl 0.47 -> 0.57, Jogging 0.61 -> 0.78);
  /// 0.3: 0.578.
  double local_keep_last_share = 0.5;
  /// Jump penalty (a gap of the paper: case (ii) of §IV moves the local search to a candidate
  /// whatever its distance, and the particles drawn there take their transition prior from the
  /// candidate, so the MAP of eq. (2) never weighs the jump itself). Whenever the local search
  /// also draws particles around another centre (local_keep_last_share, recovery_share), each
  /// particle drawn around the search centre pays
  ///   jump_penalty · max(0, min(d/w, jump_max_distance) − jump_free_distance)
  /// on top of its MAP cost, d its distance from the last estimate and w the last box's width
  /// (jump_max_distance 0: no cap). A candidate within jump_free_distance box widths moves the
  /// estimate freely; farther, it must fit better than the particles of the other cloud by the
  /// penalty. After an unconfident frame with no candidate the search centre is the last
  /// estimate itself, and the penalty only adds to the prior of particles that strayed beyond
  /// the free distance. 0 = off (the paper; config/l2rls_only.yaml keeps it off, and
  /// config/global_search_only.yaml keeps it on with use_mirror, which needs it: see there).
  /// Cost: a far jump in case (ii) needs a fit better by the penalty, so a target that jumps 3
  /// box widths with its look changed (θ* 0.64) is not followed while the other cloud exists
  /// (test_integration.cpp); a candidate above τ̄c (case (i)) is still accepted anywhere.
  /// Measured (full SHT, seven OTB sequences, mean IoU over seeds 1-6 / 7-12 / 13-24; without
  /// it: 0.648 / 0.649 / 0.641, 24-seed mean 0.645):
  ///   0.5 beyond 0.3, no cap (adopted): 0.659 / 0.653 / 0.647, mean 0.651; Bird2 (24 seeds)
  ///   0.505 -> 0.521;
  ///   the same capped at 1 box width: 0.655 / 0.652 / 0.644, mean 0.649, and the runner's
  ///   re-acquisition in test_occlusion's exit case falls to 0.317 (floor 0.55; 0.614 uncapped,
  ///   0.695 without the penalty);
  ///   only after a confident frame (not in the recovery search): 0.641 (seeds 1-12) / 0.640;
  ///   uncapped, 0.25 beyond 0.3: 0.648 (seeds 1-6); 0.5 beyond 0.5: 0.653; 1 beyond 0.3:
  ///   0.647 / 0.645 (seeds 1-6 / 7-12).
  /// docs/ACCURACY.md, "A jump penalty".
  double jump_penalty = 0.5;
  /// Distance (in last-box widths) within which a candidate moves the estimate without penalty.
  double jump_free_distance = 0.3;
  /// Distance (in last-box widths) beyond which the penalty stops growing; 0 = no cap. A cap
  /// lets a target that truly jumps far pay at most jump_penalty·(jump_max_distance −
  /// jump_free_distance) (1 follows the 3-box-width jump above).
  double jump_max_distance = 0.0;
  /// Re-acquisition memory (a gap: neither L2-RLS nor the paper says where to search after an
  /// occlusion). While the last frame was not confident (status low confidence or lost), the
  /// share recovery_share of the local search's particles is drawn around the last estimate
  /// that was confident (status tracking), for at most recovery_frames frames after it; the
  /// rest stay around the last estimate. A hidden target reappears near where it was last
  /// seen, while the estimate, with nothing to follow, slides onto whatever the occluder
  /// resembles (Jogging-1: the sign on the pole). 0 switches it off.
  /// Measured (means over seeds 1-3, the seven OTB sequences): L2-RLS alone 0.471 -> 0.554
  /// (Jogging-1 0.18 -> 0.77; Boy loses 0.05 over seeds 1-8, 0.62 -> 0.57), L2-RLS + global
  /// search 0.564 -> 0.568, full SHT 0.563 -> 0.569 and centre error 17.2 -> 15.0 px. Share 0.3:
  /// L2-RLS alone 0.532 (seed 1); drawn in addition to the 600 instead of in place: the same.
  double recovery_share = 0.5;
  /// 10 frames: too short for the pole (L2-RLS alone 0.470, Jogging-1 lost); 60: 0.513
  /// (MountainBike 0.63 -> 0.37, the stale state wins).
  int recovery_frames = 30;

  // ---- L2-RLS observation model (Xiao et al. 2014) ----------------------------------------
  int max_basis = 16;                ///< PCA basis vectors kept
  int update_interval = 5;           ///< patches per incremental-PCA batch
  double forgetting_factor = 0.95;   ///< IVT "ff" applied to the old subspace at each batch
  double lambda = 5e-6;              ///< ridge weight λ of the PCA coefficients c
  double square_lambda = 5e-6;       ///< ridge weight λe of the square-template coefficients a
  double occlusion_threshold = 0.15; ///< τ_occ: |e| at or above this marks a pixel occluded
  double occlusion_penalty = 1.0;    ///< δc: weight of ‖e‖₁ in the likelihood
  double likelihood_scale = 0.1;     ///< σ_L: per-pixel error that divides the exponent (calibration)
  double occlusion_ratio_add = 0.1;  ///< below: patch enters the PCA update unchanged
  double occlusion_ratio_skip = 0.6; ///< above: patch is left out of the PCA update
  /// The estimate updates the models only above this confidence. 0.21 with the full SHT (set
  /// with tau_low, see there; 0.3 before). L2-RLS alone needs 0.3: at 0.21 with motion prior
  /// weight 0.195 it falls from 0.554 to 0.454 mean IoU over seeds 1-3 (Jogging-1 0.77 -> 0.38:
  /// without the colour cue, the model learns the drift), so config/l2rls_only.yaml keeps 0.3.
  double update_min_confidence = 0.21;

  // ---- saliency-guided global search (paper §III, §IV) ------------------------------------
  bool use_global_search = true;     ///< false = the paper's NSGS ablation
  int saliency_size = 200;           ///< side of the resized frame the 19 maps are computed on
  double saliency_lambda = 0.05;     ///< λS of the ridge regression for w_S
  double distance_penalty = 2.0;     ///< δs of the distance prior exp(-δs·Dis/maxDis)
  double binarize_threshold = 0.5;   ///< δb relative to the map's maximum
  int min_region_area = 20;          ///< σs, pixels of the 200x200 map
  int max_candidates = 8;            ///< at most this many regions (largest first) become candidates
  /// Patches scored per candidate (1 = the centroid only, as the paper). 16 measured: seven-
  /// sequence mean IoU 0.553 -> 0.584 (L2-RLS + global search), DragonBaby 0.40 -> 0.54.
  int candidate_samples = 16;
  /// With more regions than this (> 0), only the this-many best centroids get the samples
  /// (coarse to fine: 8 + 2·15 patches at most instead of 128). Measured neutral: mean over 7
  /// sequences and seeds 1-4 0.548 with 2 against 0.550 with 0 (every candidate).
  int candidate_refine_top = 2;
  /// Case 2 with a candidate farther than dual_min_distance box widths from the last estimate:
  /// local search around both, the more confident estimate wins (see global_search.cpp).
  /// Off: mean over 7 sequences, seeds 1-4, 0.549 on (distance 0) against 0.550 off (Boy
  /// +0.03, Jogging and DragonBaby seed-dependent), and it doubles the local search there.
  bool dual_local_search = false;
  double dual_min_distance = 0.5;
  /// Mirror hypothesis (not in the paper; a gap it names: "most of the trackers cannot handle
  /// the mirror rotation when the bird walks back", Bird2, which it leaves to the superpixel
  /// colour cue). The saliency candidates are scored by the L2-RLS model as they are and
  /// flipped left-right (one batch; the better of the two counts for θ*). When the flipped
  /// view wins, the particles drawn around that candidate in case 2 are scored flipped too; if
  /// one of them becomes the estimate, the model's orientation is mirrored from then on
  /// (TrackResult::mirrored): every patch is flipped before it is scored or learnt, so the
  /// model goes on learning the target as it first saw it. Costs 0.1 ms a frame (the scoring).
  /// Measured (docs/ACCURACY.md, "A mirror hypothesis"), mean IoU, seven sequences:
  ///  - L2-RLS + global search (config/global_search_only.yaml, seeds 1-12): with it and the
  ///    jump penalty 0.580 (Bird2 0.601), neither 0.570 (Bird2 0.433), the jump penalty alone
  ///    0.571, the mirror alone 0.565. On in that configuration.
  ///  - Full SHT (seeds 1-6): 0.647 against 0.659. Bird2 0.652 against 0.539, but Boy 0.766
  ///    against 0.827 and DragonBaby 0.540 against 0.655: a face or a tumbling child looks much
  ///    the same flipped, and the flips a near tie decides teach the model mirrored views. The
  ///    colour cue already follows Bird2's turn there; off by default.
  bool use_mirror = false;
  /// τc: below, local search around the last estimate; above, case 2 (around the candidate).
  /// 0.165, set with update_min_confidence 0.21 and motion_prior_weight 0.195 (see there): the
  /// three values σ_L = 0.13 would give at σ_L = 0.1 (a confidence c at σ_L 0.13 is c^1.3 at 0.1,
  /// the prior weighs 1.3× as much), with the status thresholds left where they are. Full SHT,
  /// 7 sequences, mean IoU, seeds 1-3 / 4-6:
  ///   τc 0.30, gate 0.3, weight 0.15 (before):  0.601 / 0.592
  ///   τc 0.25 alone:                            0.624 / 0.619 (0.20: 0.608, 0.22: 0.612,
  ///                                             0.27: 0.606, 0.35: 0.587 over seeds 1-3)
  ///   σ_L 0.12 / 0.13 / 0.15 / 0.17 with τc 0.25: 0.617 / 0.629 / 0.620 / 0.565
  ///   τc 0.165, gate 0.21, weight 0.195:        0.640 / 0.631
  ///   the same with τcw 0.354, τ̄c 0.75:        0.640; with τc 0.13 / 0.20 / 0.25 then:
  ///                                             0.639 / 0.627 / 0.614
  ///   τc 0.165 (τcw 0.354, τ̄c 0.75) alone:      0.618
  ///   gate 0.21 and weight 0.195 at τc 0.25:    0.618
  ///   rounded to τc 0.15, gate 0.2, weight 0.2: 0.627 / 0.632
  /// The paper gives τc ∈ [0.2, 0.45] for its own confidence scale, which this package's
  /// calibration (σ_L, l2rls.cpp) does not reproduce. A low τc moves the search to a candidate
  /// more often; the superpixel matching then ranks the candidate's particles against those kept
  /// around the last estimate. Without the superpixel matching the L2-RLS confidence alone must
  /// vouch for the candidate and a low τc loses the target: L2-RLS + global search 0.536 at
  /// τc 0.25 against 0.568 at 0.30 (Boy 0.74 -> 0.54), so config/global_search_only.yaml keeps
  /// the values its figures were measured with (τc 0.30, gate 0.3, weight 0.15).
  double tau_low = 0.165;
  /// τ̄c: above, accept the candidate and skip local search. 0.8, the top of the paper's range:
  /// an accepted candidate is one of candidate_samples coarse positions, no local search
  /// refines it; at 0.6 that cost Boy 0.72 -> 0.61 (seeds 1, 2; mean over 7 sequences and
  /// seeds 1-4: 0.528 at 0.6, 0.550 at 0.8, 0.55 at 0.95).
  double tau_high = 0.8;
  double tau_weight = 0.45;          ///< τcw: above, re-learn w_S (τc < τcw < τ̄c)

  // ---- superpixel HSV matching and joint likelihood (paper §V-A) --------------------------
  bool use_superpixel_matching = true;  ///< false = the paper's NSM ablation
  int num_superpixel_candidates = 70;   ///< Ns
  int num_superpixels = 16;             ///< N_h, SLIC regions wanted per patch
  /// SLIC iterations. 1 with 16×16 patches: the superpixel stage 12.6 -> 2.1 ms a frame and a
  /// cue as good in isolation (superpixel_matching.hpp); full SHT 2 seeds 0.535 (32 px, 5 it.)
  /// vs 0.517 (16 px, 1 it.), equal within the ±0.03 seed noise.
  int slic_iterations = 1;
  int superpixel_mode = static_cast<int>(SuperpixelMode::kPerPatch);  ///< see SuperpixelMode
  int superpixel_patch_size = 16;       ///< side of the warped colour patch SLIC runs on (see above)
  double histogram_sharpness = 10.0;    ///< k_o of eq. (hisbin)
  double histogram_error_offset = 1.0;  ///< k_h of e_h = 1/(k_h + L_h)
  double template_rate = 0.95;          ///< γ of the H_t update
  /// ρ: share of the first frame's histogram H_1 in what each H_t update learns,
  /// H_t ← γ H_t + (1 − γ)((1 − ρ) H* + ρ H_1); 0 = the paper's eq. (htupdate). Gap: with ρ = 0
  /// H_t forgets H_1 at rate γ and learns whatever the box sits on. On Girl the box shrinks onto
  /// the face (frames 201-241), H_t becomes the skin alone, and the colour cue then pulls the box
  /// down off the hair onto chin and neck (top edge 10-16 px low from frame 281; Girl 0.536 with
  /// seed 1, 0.681 without the colour cue). Full SHT, 7 sequences, mean IoU over seeds 1-3 /
  /// 4-6 / all six:
  ///   ρ 0 (the paper): 0.640 / 0.631 / 0.635   ρ 0.3: 0.637 / 0.648 / 0.643
  ///   ρ 0.5: 0.642 / 0.648 / 0.645             ρ 0.6: 0.642 / 0.655 / 0.648
  ///   ρ 0.7: 0.639 / 0.642 / 0.640             ρ 0.8: 0.650 / 0.633 / 0.642
  ///   ρ 0.9: 0.644 / 0.630 / 0.637             ρ 1 (H_t = H_1, never learnt): 0.631 (1-3)
  /// Girl 0.59 -> 0.62-0.66 at every ρ in 0.3-0.9 (seeds 1-3). 0.6, the best six-seed mean; the
  /// values 0.3-0.8 lie within the seed noise (±0.007 on a six-seed mean) of it.
  double template_anchor = 0.6;
  double appearance_weight = 0.5;       ///< μ1 (μ2 = 1 − μ1)
  /// true: the Ns candidates are ranked by the joint likelihood times the transition prior
  /// (the MAP of eq. (2)), e_v1 being the L2-RLS error alone; false: the prior is folded into
  /// e_v1 before the range normalisation of eq. (condce). Measured (2 seeds, full SHT): 0.551
  /// vs 0.533 without local_keep_last_share, 0.561 vs 0.585 with it: left false.
  bool joint_motion_prior = false;

  // ---- linear refinement search (paper §V-B) ----------------------------------------------
  bool use_refinement = true;     ///< false = the paper's NLRS ablation (MAP)
  int num_refine = 5;             ///< Nl
  double refine_kappa = 0.005;    ///< κ
  double refine_ridge = 1e-6;     ///< added to MᵀM (relative to its trace) against singularity
  int refine_max_iterations = 20; ///< iteration cap
  double refine_tolerance = 1e-6; ///< stop when ‖α(i+1) − α(i)‖∞ is below
  /// Occlusion-aware refinement: the rows (pixels) of M and D that the square templates mark
  /// occluded (|e| ≥ τ_occ) in any of the Nl candidates are left out of eq. (refin), whose
  /// PCA-only dictionary would otherwise fit the occluder. Gap: the paper's D there is the PCA
  /// template alone, with no occlusion term.
  bool refine_mask_occlusion = true;
  /// Accept the refined state x̂ = Σα_i x_i only when its own L2-RLS cost (the MAP cost of the
  /// particles) is no worse than that of the best candidate x*_1; otherwise keep x*_1. Gap: the
  /// paper combines patches but outputs a combination of states, whose patch it never checks
  /// (and notes the refinement "degrades the accuracy" on a minority of frames).
  bool refine_guard = true;

  // ---- scale filter (not in the paper; scale_filter.hpp) -----------------------------------
  /// After the local search, the estimate's scale is re-estimated by a discriminative
  /// correlation filter over scales (DSST's scale filter, HOG features), trained on the
  /// estimates that update the models. Gap: the L2-RLS likelihood favours too small a box
  /// (docs/ACCURACY.md). Measured (full SHT, seven OTB sequences, means over 3 seeds):
  /// seeds 1-3 0.569 -> 0.601, seeds 4-6 0.582 -> 0.592 (Dog 0.35 -> 0.49, Boy 0.74 -> 0.80,
  /// Girl 0.51 -> 0.57; Bird2 0.49 -> 0.47, DragonBaby 0.53 -> 0.52). Seeds 1-3 otherwise:
  /// rate 0.005 0.576 (MountainBike 0.44); rate 0.025 (DSST's) 0.585 (DragonBaby 0.46), and at
  /// that rate scale_filter_sigma_scale 0.02 / 0.001 0.555 / 0.572, cell 8 with 17 scales at
  /// 1.03 0.565.
  bool use_scale_filter = true;
  int scale_filter_scales = 33;      ///< scale samples (odd), as DSST
  double scale_filter_step = 1.02;   ///< ratio between neighbouring samples, as DSST
  int scale_filter_cell = 4;         ///< HOG cell on the 32×32 sample (2, 4, 8 or 16)
  double scale_filter_rate = 0.01;   ///< learning rate (DSST: 0.025)
  double scale_filter_lambda = 0.01; ///< regularisation λ, as DSST
  /// std. dev. of log(s) of the particles, and of the transition prior, while the scale filter
  /// is on: the filter sets the scale, the particles need to explore it only a little.
  double scale_filter_sigma_scale = 0.005;
  /// After the scale filter, the aspect ratio (height/width) is re-estimated by the same filter
  /// run over aspect at a constant area (ScaleFilter::Axis::kAspect; its samples, step, HOG
  /// cell, rate and λ are the scale filter's). Gap: the particles explore the aspect only with
  /// σ_a 0.005 (IVT's), and the scale filter changes width and height together, so a target
  /// whose shape changes keeps the first frame's ratio (Dog: the ground truth's width/height
  /// goes between 0.93 and 1.38). Works with or without the scale filter.
  /// Off: measured (full SHT, seven OTB sequences, mean IoU) 0.644 / 0.652 over seeds 1-3 / 4-6
  /// against 0.642 / 0.655 without it. It mends Dog (0.486 -> 0.539 and 0.536 -> 0.568) and
  /// costs MountainBike as much (0.646 -> 0.612 and 0.646 -> 0.608). Its answer leans to 1
  /// when the box's size is off: on a 60×60 target stretched 1.166×, a 60×60 box is answered
  /// 1.149, a 62×64.8 box 1.0 (true change 1.116); in the tracker the scale filter's errors
  /// come first (test_scale_filter.cpp follows a stretch with the scale filter off). With 17
  /// samples at 1.03: 0.643 (seeds 1-3); the factor applied half-way: 0.634.
  bool use_aspect_filter = false;
  // ---- translation filter (not in the paper; translation_filter.hpp) -----------------------
  /// A correlation filter trained on the target against its surroundings (gradient-orientation
  /// and Lab cells) scores the particles: each pays translation_filter_weight · (1 − r), r the
  /// filter's response at its centre relative to the peak. Gap: the paper's model is generative
  /// only. Measured on dev + val: docs/ACCURACY.md, "Dev + val: a model of the background";
  /// config/ablation_notf.yaml switches it off.
  bool use_translation_filter = true;
  double translation_filter_weight = 3.0;   ///< weight of 1 − r in the particles' MAP cost
  /// Centre the local search on the filter's peak instead of the last estimate.
  bool translation_filter_centre = true;
  /// A saliency candidate moves the search only if the filter answers it better than the
  /// window around the last estimate.
  bool translation_filter_check_candidates = true;
  /// The filter scores, centres and vetoes only on frames where its PSR reaches this (0: all).
  double translation_filter_min_psr = 0.0;
  /// The filter learns a frame only while its PSR reaches this (0: whenever the model learns):
  /// a weak peak means the window no longer shows the target (MOSSE's occlusion test, at the
  /// value Bolme et al. give for it).
  double translation_filter_update_psr = 7.0;
  double translation_filter_padding = 1.5;  ///< window = box × (1 + padding)
  int translation_filter_cell = 4;          ///< cell side, pixels of the resampled window
  double translation_filter_sigma = 0.1;    ///< σ of the desired response / target side
  double translation_filter_lambda = 0.01;  ///< regularisation λ
  double translation_filter_rate = 0.02;    ///< learning rate
  /// The filter's spatial support in target sizes (0 = the whole window, as DSST).
  double translation_filter_support = 1.2;
  /// The share of the filter kept outside that support (1 = the whole filter).
  double translation_filter_support_floor = 0.25;
  /// Share of the colour model's response (target against window histograms, as Staple) in the
  /// filter's; 0 = the correlation filter alone.
  double translation_filter_colour_weight = 0.0;
  double translation_filter_colour_rate = 0.04;  ///< learning rate of the colour histograms

  /// The σ of log-scale in force: scale_filter_sigma_scale with the scale filter, else
  /// sigma_scale.
  double effectiveSigmaScale() const {
    return use_scale_filter ? scale_filter_sigma_scale : sigma_scale;
  }

  // ---- reported status ---------------------------------------------------------------------
  /// Confidence below: status kLowConfidence. With the translation filter it steers the search
  /// only (recovery_share, local_keep_last_share), and status_low_psr sets the reported status.
  double low_confidence_threshold = 0.35;
  double lost_threshold = 0.15;            ///< confidence below: status kLost
  /// With the translation filter, the reported status is low confidence while the filter's
  /// peak-to-sidelobe ratio is below status_low_psr, lost below status_lost_psr (0: off);
  /// calibrated on dev + val (docs/ACCURACY.md, "A status a robot can act on").
  double status_low_psr = 11.0;
  double status_lost_psr = 0.0;

  /// Every problem found, one message per bad value naming it and its allowed range.
  std::vector<std::string> validate() const;
  /// True when validate() finds nothing.
  bool valid() const { return validate().empty(); }

  /// Set one parameter from text ("600", "0.5", "true"). Returns false and fills *error on an
  /// unknown name or unparsable value (range is checked by validate()).
  bool set(const std::string& name, const std::string& value, std::string* error);
  /// Current value of a parameter as text; empty if the name is unknown.
  std::string get(const std::string& name) const;
};

/// Kind of a parameter in the table.
enum class ParamType { kBool, kInt, kDouble };

/// One row of the parameter table (drives --set, YAML files, dynamic_reconfigure and docs).
struct ParamInfo {
  std::string name;
  ParamType type;
  double min_value;
  double max_value;
  std::string stage;        ///< particle_filter, l2rls, global_search, superpixel, refinement, status
  bool needs_reinit;        ///< true: a change applies at the next init only
  std::string description;
  std::function<double(const Params&)> read;
  std::function<void(Params&, double)> write;
};

/// The table of all parameters, in declaration order.
const std::vector<ParamInfo>& paramTable();

}  // namespace sht
