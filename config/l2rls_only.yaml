# The L2-RLS particle-filter baseline alone: no global search, no superpixel matching, no
# refinement (all three stages of SHT off), and no scale filter (not in the paper).
use_global_search: false
use_superpixel_matching: false
use_refinement: false
use_scale_filter: false
# update_min_confidence 0.3 and motion_prior_weight 0.15, the values the L2-RLS figures were
# measured with: the defaults (0.21, 0.195) are set for the full SHT, and without its colour cue
# they cost L2-RLS alone 0.554 -> 0.454 mean IoU over seeds 1-3 (docs/ACCURACY.md#tau_low).
update_min_confidence: 0.3
motion_prior_weight: 0.15
# No jump penalty (jump_penalty, set for the full SHT; measured with the paper's unpenalised
# search): the L2-RLS figures stay those of issue 2.
jump_penalty: 0.0
use_translation_filter: false
# No constant-velocity prediction (motion_velocity_share, set for the full SHT).
motion_velocity_share: 0.0
