# SHT without the translation filter (translation_filter.hpp; not in the paper): the defaults
# before it, with the L2-RLS model as the only appearance model of the local search.
use_translation_filter: false
