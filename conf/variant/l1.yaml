# @package _global_
# experiment=compare: the l1 controller (it uses no network).
defaults:
  - override /controller: l1
