# L2-RLS with the saliency-guided global search and the integration mechanism only
# (superpixel matching and refinement off: NSM + NLRS; no scale filter, which is not in the paper).
use_global_search: true
use_superpixel_matching: false
use_refinement: false
use_scale_filter: false
# tau_low (τc) 0.30, update_min_confidence 0.3 and motion_prior_weight 0.15, the values this
# configuration's figures were measured with: the defaults (0.165, 0.21, 0.195) are set for the
# full SHT. Without the superpixel matching only the L2-RLS confidence vouches for a candidate:
# at τc 0.25 this configuration falls to 0.536 mean IoU (seeds 1-3) against 0.568 at 0.30, and
# the default gate and weight cost it 0.568 -> 0.555 (docs/ACCURACY.md#tau_low).
tau_low: 0.3
update_min_confidence: 0.3
motion_prior_weight: 0.15
# The mirror hypothesis on the saliency candidates (use_mirror, params.def) with the jump
# penalty at its default (0.5): without the superpixel colour cue, nothing else lets the L2-RLS
# model recognise a target that has turned round (Bird2 after frame 57). Mean IoU over seeds
# 1-12, seven sequences: 0.580 with both, 0.570 with neither (Bird2 0.601 / 0.433, DragonBaby
# 0.496 / 0.512), 0.571 with the jump penalty alone, 0.565 with the mirror alone
# (docs/ACCURACY.md, "A mirror hypothesis").
use_mirror: true
use_translation_filter: false
# No constant-velocity prediction (motion_velocity_share, set for the full SHT).
motion_velocity_share: 0.0
