# L2-RLS with the saliency-guided global search and the integration mechanism only
# (superpixel matching and refinement off: NSM + NLRS; no scale filter, which is not in the paper).
use_global_search: true
use_superpixel_matching: false
use_refinement: false
use_scale_filter: false
