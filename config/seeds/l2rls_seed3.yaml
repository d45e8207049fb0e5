# L2-RLS alone (as config/l2rls_only.yaml) with another seed of the particle generator.
use_global_search: false
use_superpixel_matching: false
use_refinement: false
use_scale_filter: false
seed: 3
