# SHT without the scale filter (not in the paper, docs/ACCURACY.md#use_scale_filter), so the
# particles' scale spread is sigma_scale again. With template_anchor: 0 as well (the paper's HSV
# template update) this is the paper's SHT: mean IoU 0.577 on the seven shared sequences at 9186e65, where
# the code was that of template_anchor 0.
use_scale_filter: false
