# @package _global_
# Indoors: ADIS16448 IMU + motion capture (conf/sensors/mocap.yaml), the error-state EKF, and one
# control period (2 ms) from measurement to rotors (PX4's rate loop runs once per IMU sample;
# the estimator and the controller of a period act in the next: one period).
defaults:
  - override /sensors: mocap
  - override /estimator: ekf
sim:
  compute_delay: 0.002
