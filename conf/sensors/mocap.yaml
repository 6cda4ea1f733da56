# Indoors: an IMU and a motion-capture system. Schema: quadnn.sensors.suite.SensorsConf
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
  # a Vicon/OptiTrack-class system: sub-millimetre markers at 100 Hz (RotorPy's MotionCapture
  # sensor defaults to 100 Hz and 0.5 mm; Vicon quotes a few ms of system latency). The
  # velocity is a filtered difference of positions (1 cm/s); the heading is the marker frame's.
  rate: 100.0                 # Hz
  latency: 0.004              # s (two control periods)
  position_sigma: 0.0005      # m
  velocity_sigma: 0.01        # m/s
  heading_sigma: 0.002        # rad
  dropout: 0.0
extra: []
