# With the translation filter on (config/translation.yaml): the saliency candidates move the search without the translation filter's check.
translation_filter_check_candidates: false
use_translation_filter: true
