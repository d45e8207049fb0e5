# L2-RLS alone (as config/l2rls_only.yaml) with another seed of the particle generator.
use_global_search: false
use_superpixel_matching: false
use_refinement: false
use_scale_filter: false
seed: 3
# update_min_confidence 0.3 and motion_prior_weight 0.15, the values the L2-RLS figures were
# measured with: the defaults (0.21, 0.195) are set for the full SHT, and without its colour cue
# they cost L2-RLS alone 0.554 -> 0.454 mean IoU over seeds 1-3 (docs/ACCURACY.md#tau_low).
update_min_confidence: 0.3
motion_prior_weight: 0.15
# No jump penalty, as config/l2rls_only.yaml.
jump_penalty: 0.0
use_translation_filter: false
# No constant-velocity prediction, as config/l2rls_only.yaml.
motion_velocity_share: 0.0
