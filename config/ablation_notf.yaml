# SHT without the translation filter (use_translation_filter false): the generative models and
# the L2-RLS status alone, to show what the filter adds.
use_translation_filter: false
