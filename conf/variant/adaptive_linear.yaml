# @package _global_
# experiment=compare: the adaptive controller with both networks of architecture `linear` (conf/network/linear.yaml).
defaults:
  - override /controller: adaptive
  - override /network: linear
