# The flight computer reads the true state (quadnn.estimators.truth).
name: truth
options: {}
