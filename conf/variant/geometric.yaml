# @package _global_
# experiment=compare: the geometric controller (it uses no network).
defaults:
  - override /controller: geometric
