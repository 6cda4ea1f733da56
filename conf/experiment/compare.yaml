# @package _global_
# The comparison (issues 10 and 29): every controller, and the adaptive controller with each network
# architecture (conf/variant/), x mean wind {0, 4, 8, 12} m/s x 5 turbulence seeds, on the paper
# scenario (figure-eight) and on a helix; paper wind (light turbulence + 3 m/s cross gust); on the
# realism axis sensing = ideal (exact state), indoor (motion capture + IMU, EKF, 2 ms delay) and
# outdoor (RTK GNSS + IMU, EKF, 4 ms delay), all with the Iris motors (vehicle=iris_motors: the
# paper airframe with RotorS / PX4's sourced motor time constants).
# 7 x 2 x 4 x 5 x 3 = 840 jobs, compiled backend, time series at 2 Hz (for the estimator's error):
#   python experiments/compare.py          # the sweep, its tables and figure (README, docs/results.md)
#   quadnn-fly -m experiment=compare && quadnn-collect multirun/compare-<hash> --markdown
# The ideal-world comparison of issue 10 (instant rotors, exact state) is
#   quadnn-fly -m experiment=compare sensing=ideal vehicle=paper
defaults:
  - override /wind: paper
  - override /sim: default
  - override /vehicle: iris_motors
name: compare
figures: false
sim:
  backend: compiled
  log_every: 250   # 2 Hz: est_rmse_x / est_rmse_R from 40 samples after the transient
hydra:
  sweeper:
    params:
      variant: geometric,geometric_integral,l1,adaptive_mlp,adaptive_deep,adaptive_rbf,adaptive_linear
      trajectory: figure8,helix
      wind.speed: 0,4,8,12
      sim.seed: range(0,5)
      sensing: ideal,indoor,outdoor
