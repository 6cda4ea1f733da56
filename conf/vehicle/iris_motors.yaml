# The paper airframe with the motor constants of the RotorS / PX4 Gazebo Iris model
# (gazebo_motor_model in iris.sdf: timeConstantUp 0.0125 s, timeConstantDown 0.025 s): a motor
# that spins up twice as fast as it spins down (docs/model.md sections 8 and 9). Everything else
# as paper.yaml.
defaults:
  - paper
  - _self_
tau_up: 0.0125
tau_down: 0.025
