# config/translation.yaml with another seed of the particle generator (the benchmark's seed group).
use_translation_filter: true
seed: 2
