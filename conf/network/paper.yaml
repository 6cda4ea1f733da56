# The paper's inputs: [1, x, v] (position) and [1, E(R), Omega] (attitude), sigmoid, 10 hidden.
# Restates the defaults of quadnn.params (POSITION_NET, ATTITUDE_NET; a test keeps them equal).
# Gains chosen by a scan on the paper scenario (docs/choices.md: adaptation gains).
position:
  activation: sigmoid
  hidden: 10
  features: state
  gamma_w: 4.0
  gamma_v: 0.2
  kappa: 0.001
  W_max: 12.8         # |Delta1_bar| <= W_max sqrt(hidden + 1) = 42.5 N = m g (quadnn/params.py)
  V_max: 30.0
  c: 1.0           # c1 < sqrt(k_x/m) = sqrt(controller.gains.kx_per_kg) = 4 (eq. c10)
  init_scale: 0.1
attitude:
  activation: sigmoid
  hidden: 10
  features: euler
  gamma_w: 1.0
  gamma_v: 0.25
  kappa: 0.01
  W_max: 0.3          # |Delta2_bar| <= 1.0 N m
  V_max: 30.0
  c: 1.0           # c2 < sqrt(kR lambda_m(J)) / lambda_M(J) = 6.2 (eq. c20)
  init_scale: 0.1
