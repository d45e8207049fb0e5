# The saliency candidates move the search without the translation filter's check.
translation_filter_check_candidates: false
