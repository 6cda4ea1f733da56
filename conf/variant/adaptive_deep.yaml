# @package _global_
# experiment=compare: the adaptive controller with both networks of architecture `deep` (conf/network/deep.yaml).
defaults:
  - override /controller: adaptive
  - override /network: deep
