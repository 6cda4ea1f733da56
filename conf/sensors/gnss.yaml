# Outdoors without corrections: an IMU, standalone GNSS (metre level) and a magnetometer's heading.
imu:
  # Analog Devices ADIS16448 in the Kalibr/PX4 convention, the defaults of PX4's Gazebo IMU plugin
  # (gazebo_imu_plugin.cpp; quadnn.sensors.imu.ADIS16448)
  gyro:
    noise_density: 3.3937e-4        # rad/s/sqrt(Hz)
    random_walk: 3.8785e-5          # rad/s^2/sqrt(Hz)
    bias_correlation_time: 1000.0   # s
    turn_on_bias_sigma: 0.0087      # rad/s (0.5 deg/s)
  accel:
    noise_density: 4.0e-3           # m/s^2/sqrt(Hz)
    random_walk: 6.0e-3             # m/s^3/sqrt(Hz)
    bias_correlation_time: 300.0    # s
    turn_on_bias_sigma: 0.196       # m/s^2 (20 mg)
  rate: 500.0                       # Hz (the datasheet allows up to 819.2 Hz; at the control rate)
  position: [0.0, 0.0, 0.0]         # m, at the centre of mass
fix:
  # a standalone GNSS receiver: ~1.5 m CEP horizontal, 0.05-0.1 m/s velocity, 10 Hz, ~100 ms
  # (u-blox M8/M9 class datasheets); the heading from a magnetometer (~1 deg)
  rate: 10.0                  # Hz
  latency: 0.1                # s
  position_sigma: 1.0         # m
  velocity_sigma: 0.1         # m/s
  heading_sigma: 0.02         # rad
  dropout: 0.05
extra: []
