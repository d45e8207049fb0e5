# The full SHT with the translation filter (translation_filter.hpp; not in the paper): a
# correlation filter of the target against its surroundings, its support cut to 1.2 target
# sizes, scores the local search's particles, centres the search on its peak and vetoes saliency
# candidates it does not prefer; the reported status comes from its peak-to-sidelobe ratio
# (status_low_psr). Its other values are the defaults. Not the default yet: measured on dev + val
# and what it still breaks in docs/ACCURACY.md, "Dev + val: a model of the background".
use_translation_filter: true
