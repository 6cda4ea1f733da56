# @package _global_
# The comparison (issue 10): every controller, and the adaptive controller with each network
# architecture (conf/variant/), x mean wind {0, 4, 8, 12} m/s x 5 turbulence seeds, on the paper
# scenario (figure-eight) and on a helix; paper wind (light turbulence + 3 m/s cross gust).
# 7 x 4 x 5 x 2 = 280 jobs, compiled backend, no time series (metrics are computed online):
#   quadnn-fly -m experiment=compare && quadnn-collect multirun/compare-<hash> --markdown
defaults:
  - override /wind: paper
  - override /sim: default
name: compare
figures: false
sim:
  backend: compiled
  log_every: 0
hydra:
  sweeper:
    params:
      variant: geometric,geometric_integral,l1,adaptive_mlp,adaptive_deep,adaptive_rbf,adaptive_linear
      trajectory: figure8,helix
      wind.speed: 0,4,8,12
      sim.seed: range(0,5)
