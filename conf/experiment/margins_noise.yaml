# @package _global_
# Sensor-noise margins (issue 29): per controller, the largest sensors.noise_scale (every noise of
# the indoor IMU and motion capture times k, the EKF tuned to it) at which it flies every seed with
# a position RMSE at most twice its own ideal one (sensing=ideal: exact state, no delay), by
# bisection on a log scale over [1, 1000] (hydra/sweeper=bisect: quadnn/bisect.py); the paper
# scenario on the Iris motors; 7 controllers x 3 seeds x (1 baseline + 2 ends + <= 7 halvings)
# <= 210 jobs:
#   python experiments/margins.py          # both margins, the table and figure (README)
#   quadnn-fly -m experiment=margins_noise  # this search alone: <sweep dir>/margins.parquet
defaults:
  - override /wind: paper
  - override /vehicle: iris_motors
  - override /sensing: indoor
  - override /hydra/sweeper: bisect
name: margins_noise
figures: false
sim:
  backend: compiled
  log_every: 0
hydra:
  sweeper:
    key: sensors.noise_scale
    low: 1.0
    high: 1000.0
    scale: log
    iterations: 7
    seeds: 3
    metric: rmse_ex
    factor: 2.0
    baseline: [sensing=ideal]
    params:
      variant: geometric,geometric_integral,l1,adaptive_mlp,adaptive_deep,adaptive_rbf,adaptive_linear
