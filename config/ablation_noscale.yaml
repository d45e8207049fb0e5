# SHT as the paper has it: every stage of the paper on, the scale filter (not in the paper,
# params.hpp use_scale_filter) off, so the particles' scale spread is sigma_scale again.
use_scale_filter: false
