# config/translation.yaml with another seed of the particle generator (the benchmark's seed group).
use_translation_filter: true
translation_filter_weight: 3.0
translation_filter_check_candidates: true
seed: 5
