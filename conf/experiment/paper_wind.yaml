# @package _global_
# controller {geometric, adaptive} x mean wind {0, 4, 8, 12} m/s x 5 turbulence seeds (40 jobs):
#   python experiments/fly.py -m experiment=paper_wind
defaults:
  - override /wind: paper
  - override /trajectory: figure8
name: paper_wind
figures: false
hydra:
  sweeper:
    params:
      controller: geometric,adaptive
      wind.speed: 0,4,8,12
      sim.seed: range(0,5)
