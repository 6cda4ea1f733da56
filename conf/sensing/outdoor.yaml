# @package _global_
# Outdoors: ADIS16448 IMU + RTK GNSS at 10 Hz with 100 ms latency and a magnetometer heading
# (conf/sensors/rtk.yaml), the error-state EKF, and two control periods (4 ms) of compute delay
# (a companion computer's controller sending commands to the flight controller's mixer).
defaults:
  - override /sensors: rtk
  - override /estimator: ekf
sim:
  compute_delay: 0.004
