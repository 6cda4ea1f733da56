# Error-state EKF on SO(3) x R^9 with gyro and accelerometer biases (quadnn.estimators.ekf;
# options in EkfOptions: the initial uncertainty)
name: ekf
options: {}
