# A vehicle of the class Neural-Fly flew in its wind-tunnel experiments (O'Connell et al., Science
# Robotics 2022: a custom quadrotor of a few kilograms). AN ASSUMPTION, not that drone's data: its
# mass, inertia and rotors are not sourced here. The paper airframe (paper.yaml) scaled to
#   m = 2.6 kg (assumed), arms d_h = 0.20 m (a 0.4 m motor-to-motor airframe), 10 in rotors
#   (r_p = 0.127 m), the inertia scaled as m d_h^2: J = J_paper (2.6 / 4.34) (0.20 / 0.315)^2,
# with the Iris motor time constants (iris_motors.yaml: RotorS / PX4 Gazebo, sourced). Hover near
# 900 rad/s of the 1400 rad/s limit (thrust / weight ~ 2.3, `python experiments/neural_fly.py`
# prints it). Everything else (blade aerodynamics, drag, flapping) as paper.yaml.
defaults:
  - iris_motors
  - _self_
m: 2.6
J: [0.01980, 0.02041, 0.03325]
d_h: 0.20
r_p: 0.127
