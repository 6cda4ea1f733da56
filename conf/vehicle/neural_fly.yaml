# A vehicle of the class Neural-Fly flew in its wind-tunnel experiments (O'Connell et al., Science
# Robotics 2022: a custom quadrotor of a few kilograms). AN ASSUMPTION, not that drone's data: its
# mass, inertia and rotors are not sourced here. The paper airframe (paper.yaml) scaled to
#   m = 2.6 kg (assumed), arms d_h = 0.20 m, 11 in rotors (r_p = 0.1397 m; adjacent hubs are
#   sqrt(2) d_h = 0.283 m apart, just clear of two rotor radii), the speed limit 1350 rad/s,
#   the inertia scaled as m d_h^2: J = J_paper (2.6 / 4.34) (0.20 / 0.315)^2,
# with the Iris motor time constants (iris_motors.yaml: RotorS / PX4 Gazebo, sourced). It hovers
# at 900 rad/s with a thrust-to-weight ratio of 2.25 at the limit (tests/test_neural_fly.py).
# Everything else (blade aerodynamics, drag, flapping) as paper.yaml.
defaults:
  - iris_motors
  - _self_
m: 2.6
J: [0.01980, 0.02041, 0.03325]
d_h: 0.20
r_p: 0.1397
omega_max: 1350.0
