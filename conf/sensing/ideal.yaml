# @package _global_
# The ideal world: exact state, no delay (the default; every earlier result).
defaults:
  - override /sensors: ideal
  - override /estimator: truth
sim:
  compute_delay: 0.0
