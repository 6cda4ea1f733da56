# Mahony-Hamel-Pflimlin explicit complementary filter + position/velocity Kalman filter
# (quadnn.estimators.complementary; the options' defaults and units are in ComplementaryOptions)
name: complementary
options: {}
