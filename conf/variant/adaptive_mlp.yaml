# @package _global_
# experiment=compare: the adaptive controller with both networks of architecture `mlp` (conf/network/paper.yaml).
defaults:
  - override /controller: adaptive
  - override /network: paper
