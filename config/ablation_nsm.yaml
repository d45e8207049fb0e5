# NSM ablation (paper, Fig. comval): SHT without the superpixel HSV matching.
use_superpixel_matching: false
