# The full SHT with the translation filter (translation_filter.hpp; not in the paper): a
# correlation filter of the target against its surroundings scores the local search's particles
# (weight 3), centres the search on its peak and vetoes saliency candidates it does not prefer.
# Not the default yet: measured on dev + val (docs/ACCURACY.md, "A model of the background").
use_translation_filter: true
translation_filter_weight: 3.0
translation_filter_check_candidates: true
