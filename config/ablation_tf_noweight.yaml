# With the translation filter on (config/translation.yaml): the translation filter does not score the particles (it still centres the search and checks
# the saliency candidates).
translation_filter_weight: 0.0
use_translation_filter: true
