# Lee, Leok & McClamroch 2010 airframe with Pounds X-4 rotors (docs/model.md section 5).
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
C_alpha: 0.002
K_beta: 0.25
C_d: 0.1
g: 9.81
omega_min: 0.0
omega_max: 1400.0
# motors (docs/model.md section 9): the paper's rotors are instant; the presets paper_motors and
# iris_motors set sourced time constants
tau_up: 0.0
tau_down: 0.0
omega_dot_max: 0.0
eta: [1.0, 1.0, 1.0, 1.0]
