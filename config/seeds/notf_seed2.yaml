# config/ablation_notf.yaml with another seed of the particle generator (the benchmark's seed group).
use_translation_filter: false
seed: 2
