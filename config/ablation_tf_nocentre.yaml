# With the translation filter on (config/translation.yaml): the local search stays centred on the last estimate instead of the translation filter's peak.
translation_filter_centre: false
use_translation_filter: true
