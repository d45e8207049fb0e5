# The paper's SHT: its stages (saliency-guided global search with the integration mechanism,
# L2-RLS local search, superpixel HSV matching, linear refinement search) and its updates alone.
# Every addition this package makes beyond the paper is switched off here; each is a gap-fill
# declared in include/sht_tracker/params.def, its measurements in docs/ACCURACY.md:
#   use_scale_filter       false  DSST scale filter after the local search (scale_filter.hpp);
#                                 with it off the particles' scale spread is sigma_scale again
#   use_aspect_filter      false  the same filter over the aspect ratio
#   template_anchor        0      the HSV template keeps no share of the first frame's
#                                 histogram: the paper's update H_t <- γH_t + (1 − γ)H*
#   local_keep_last_share  0      case (ii) of §IV draws every particle around the candidate
#   recovery_share         0      no particles drawn around the last confident estimate
#                                 after an unconfident frame (re-acquisition memory)
#   jump_penalty           0      no penalty on a move to a far candidate (it acts only when
#                                 the two shares above draw a second cloud)
#   candidate_samples      1      each saliency candidate scored at its centroid only
#   use_mirror             false  no left-right flipped scoring of the candidates
#   dual_local_search      false  no second local search around a far candidate
#   refine_mask_occlusion  false  the refinement's dictionary is the PCA template alone, no
#                                 occluded rows left out
#   refine_guard           false  the refined state is output without checking its cost
#   use_translation_filter false  no correlation filter of the target against its surroundings
#   saliency_size          200    the paper's 200×200 saliency frame (the default is 128)
#   motion_velocity_share  0      a random walk around the last estimate, as the paper (no
#                                 constant-velocity prediction of the centre)
# use_mirror, dual_local_search and use_aspect_filter are already off by default; they are listed so that this
# file stays the paper's if a default changes.
# Kept: every value the paper leaves open or tuned per sequence, as one set for all sequences
# (sigma_x/y 8 rather than IVT's 4, tau_low, update_min_confidence, motion_prior_weight,
# likelihood_scale, the SLIC patch size and iterations, the status thresholds). Not switchable:
# the circular hue distance of the colour histogram (superpixel_matching.hpp, kCircularHue; the
# paper's is linear). The parameters not listed keep their defaults (loadParamsYaml changes only
# the keys it finds).
use_scale_filter: false
use_aspect_filter: false
template_anchor: 0.0
local_keep_last_share: 0.0
recovery_share: 0.0
jump_penalty: 0.0
candidate_samples: 1
use_mirror: false
dual_local_search: false
refine_mask_occlusion: false
refine_guard: false
use_translation_filter: false
saliency_size: 200
motion_velocity_share: 0.0
