# No sensor: the flight computer reads the plant's true state (with estimator=truth: every result
# as before sensors existed, bit for bit). Schema: quadnn.sensors.suite.SensorsConf
imu: null
fix: null
extra: []
