# config/ablation_notf.yaml with another seed of the particle generator.
use_translation_filter: false
seed: 3
