# @package _global_
# Rotor 3 loses 30 % of its thrust and torque at t = 10 s (eta_3 = 0.7; a chipped propeller); the
# controller is not told (quadnn.events).
events:
  - t: 10.0
    set: {eta_3: 0.7}
