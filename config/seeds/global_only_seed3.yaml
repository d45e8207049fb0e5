# L2-RLS + global search (as config/global_search_only.yaml) with another seed.
use_global_search: true
use_superpixel_matching: false
use_refinement: false
use_scale_filter: false
seed: 3
