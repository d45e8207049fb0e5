# The L2-RLS particle-filter baseline alone: no global search, no superpixel matching, no
# refinement (all three stages of SHT off), and no scale filter (not in the paper).
use_global_search: false
use_superpixel_matching: false
use_refinement: false
use_scale_filter: false
