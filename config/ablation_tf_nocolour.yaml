# The translation filter's response alone, without Staple's colour merge (the default before).
translation_filter_colour_weight: 0.0
