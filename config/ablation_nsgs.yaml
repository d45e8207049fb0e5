# NSGS ablation (paper, Fig. comval): SHT without the saliency-guided global search.
use_global_search: false
