# @package _global_
# experiment=compare: the adaptive controller with both networks of architecture `rbf` (conf/network/rbf.yaml).
defaults:
  - override /controller: adaptive
  - override /network: rbf
