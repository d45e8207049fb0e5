# L2-RLS + global search (as config/global_search_only.yaml) with another seed.
use_global_search: true
use_superpixel_matching: false
use_refinement: false
use_scale_filter: false
seed: 2
# tau_low (τc) 0.30 instead of the default 0.25: without the superpixel matching only the L2-RLS
# confidence vouches for a candidate, and at 0.25 this configuration falls to 0.536 mean IoU
# (seeds 1-3) against 0.568 at 0.30 (params.hpp, tau_low).
tau_low: 0.3
