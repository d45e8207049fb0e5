# Full SHT (defaults) with another seed of the particle generator: the benchmark runs it to
# show how much the figures move with the random draws alone.
seed: 4
