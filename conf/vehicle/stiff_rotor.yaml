# The paper airframe with stiff (hingeless) fixed-pitch propellers: stiffness number S_beta = 2
# (flap frequency ratio lambda_beta = sqrt(1 + S_beta gamma/8) = 1.11/rev for the Lock number
# gamma ~ 0.95 of a 10 g blade). K_beta and C_alpha from the centre-spring equivalent rotor
# (Padfield 2007, section 3.2.1; quadnn/flapping.py: hingeless(Vehicle(), 2.0); a test keeps
# them equal): the four hub moments give ~0.23 N m of pitch in an 8 m/s wind, ~10x the paper
# vehicle's articulated rotors (K_beta 0.25). Everything else as conf/vehicle/paper.yaml.
# Units and sources of every field: quadnn/params.py (Vehicle).
m: 4.34
J: [0.0820, 0.0845, 0.1377]
d_h: 0.315
d_v: -0.007
r_p: 0.165
chord: 0.018
N_b: 2.0
C_la: 5.5
theta_0: 0.153
rho: 1.184
C_D0: 0.008
C_alpha: 0.000424   # rad/(m/s): 2 (4 theta_0/3 - lambda) / (Omega R (1 + S_beta^2))
K_beta: 16.85      # N m/rad: S_beta rho a c R^4 Omega^2 / 8, Omega = 880.8 rad/s at hover
C_d: 0.1
g: 9.81
omega_min: 0.0
omega_max: 1400.0
