# The translation filter over its whole window (translation_filter_support 0, as DSST) instead of
# cut to 1.2 target sizes.
translation_filter_support: 0.0
