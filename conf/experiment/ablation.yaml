# @package _global_
# What the attitude network buys (issue 11): geometric, the adaptive controller with the position
# network only, and with both networks, on the paper vehicle (articulated rotors, Delta_2 ~ 0.02 N m
# at 8 m/s) and the stiff-rotor vehicle (~0.23 N m), paper scenario (figure-eight, paper wind),
# mean wind {0, 4, 8, 12} m/s x 5 turbulence seeds: 3 x 2 x 4 x 5 = 120 jobs, compiled, no time series.
#   quadnn-fly -m experiment=ablation && quadnn-collect multirun/ablation-<hash> --markdown
defaults:
  - override /wind: paper
  - override /sim: default
name: ablation
figures: false
sim:
  backend: compiled
  log_every: 0
hydra:
  sweeper:
    params:
      variant: geometric,adaptive_position_only,adaptive_mlp
      vehicle: paper,stiff_rotor
      wind.speed: 0,4,8,12
      sim.seed: range(0,5)
