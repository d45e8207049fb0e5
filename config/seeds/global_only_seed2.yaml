# L2-RLS + global search (as config/global_search_only.yaml) with another seed.
use_global_search: true
use_superpixel_matching: false
use_refinement: false
use_scale_filter: false
seed: 2
# tau_low (τc) 0.30, update_min_confidence 0.3 and motion_prior_weight 0.15, the values this
# configuration's figures were measured with: the defaults (0.165, 0.21, 0.195) are set for the
# full SHT. Without the superpixel matching only the L2-RLS confidence vouches for a candidate:
# at τc 0.25 this configuration falls to 0.536 mean IoU (seeds 1-3) against 0.568 at 0.30, and
# the default gate and weight cost it 0.568 -> 0.555 (docs/ACCURACY.md#tau_low).
tau_low: 0.3
update_min_confidence: 0.3
motion_prior_weight: 0.15
# The mirror hypothesis with the jump penalty at its default, as config/global_search_only.yaml.
use_mirror: true
use_translation_filter: false
# No constant-velocity prediction, as config/global_search_only.yaml.
motion_velocity_share: 0.0
