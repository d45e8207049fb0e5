# The local search stays centred on the last estimate instead of the translation filter's peak.
translation_filter_centre: false
