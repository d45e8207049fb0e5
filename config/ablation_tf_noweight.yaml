# The translation filter does not score the particles (it still centres the search and checks
# the saliency candidates).
translation_filter_weight: 0.0
