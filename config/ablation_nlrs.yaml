# NLRS ablation (paper, Fig. comval): SHT without the linear refinement search (MAP estimate).
use_refinement: false
