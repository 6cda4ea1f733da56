# @package _global_
# experiment=compare: the geometric_integral controller (it uses no network).
defaults:
  - override /controller: geometric_integral
