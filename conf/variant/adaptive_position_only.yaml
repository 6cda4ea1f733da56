# @package _global_
# The ablation (experiment=ablation): the adaptive controller with the position network only.
defaults:
  - override /controller: adaptive
  - override /network: position_only
