# The paper airframe with motors that lag: PX4's SIH quadrotor time constant, SIH_T_TAU = 0.05 s,
# in both directions (PX4 parameter reference, SIH). It is the slow end of the published range
# (RotorPy's Crazyflie 0.05 s, Hummingbird 0.005 s), where a 4.34 kg vehicle with 0.33 m
# propellers belongs (docs/model.md sections 8 and 9). Everything else as paper.yaml.
defaults:
  - paper
  - _self_
tau_up: 0.05
tau_down: 0.05
