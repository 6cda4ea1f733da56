# @package _global_
# The paper's wind-rejection scenario (the README's main job flies it with both controllers):
# figure-eight, 25 s, 8 m/s mean wind + light Dryden turbulence + a 3 m/s cross gust at 12 s.
defaults:
  - override /wind: paper
  - override /trajectory: figure8
  - override /sim: default
name: paper_scenario
