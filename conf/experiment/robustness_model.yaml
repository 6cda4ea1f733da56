# @package _global_
# The robustness grid with the controller's model error (issue 29): every controller and architecture
# of experiment=compare x what the controller believes wrong (conf/model_error/: none, mass +-30 %,
# inertia +-30 %, thrust coefficient -20 %, rotor 3 at 70 % from t = 10 s, a +25 % payload at
# t = 10 s) x mean wind {0, 8, 12} m/s x figure-eight and helix x 3 seeds, on the Iris motors with
# outdoor sensing (RTK GNSS + IMU, EKF, 4 ms delay) in the paper wind.
# 7 x 8 x 3 x 2 x 3 = 1008 jobs, compiled backend, time series at 2 Hz (the estimator's error):
#   python experiments/robustness.py --model-error     # the sweep, the cell-by-cell claim, figure
#   quadnn-fly -m experiment=robustness_model && quadnn-collect multirun/robustness_model-<hash>
defaults:
  - override /wind: paper
  - override /sim: default
  - override /vehicle: iris_motors
  - override /sensing: outdoor
name: robustness_model
figures: false
sim:
  backend: compiled
  log_every: 250
hydra:
  sweeper:
    params:
      variant: geometric,geometric_integral,l1,adaptive_mlp,adaptive_deep,adaptive_rbf,adaptive_linear
      model_error: none,mass_plus30,mass_minus30,inertia_plus30,inertia_minus30,thrust_minus20,rotor_fault,payload
      trajectory: figure8,helix
      wind.speed: 0,8,12
      sim.seed: range(0,3)
