# Both disturbances by deep networks, every layer adapted (quadnn/nn/deep.py; Patil et al. 2022):
# two hidden layers of 8 sigmoid units; gains as the paper network's (docs/choices.md).
position:
  architecture: deep
  activation: sigmoid
  hidden: [8, 8]
  features: state
  gamma_w: 4.0
  gamma_v: 0.2
  kappa: 0.001
  W_max: 14.2          # |Delta1_bar| <= W_max sqrt(8 + 1) = m g, as the paper network (quadnn/params.py)
  V_max: 30.0
  c: 1.0
  init_scale: 0.1
attitude:
  architecture: deep
  activation: sigmoid
  hidden: [8, 8]
  features: euler
  gamma_w: 1.0
  gamma_v: 0.25
  kappa: 0.01
  W_max: 0.33          # |Delta2_bar| <= 1.0 N m
  V_max: 30.0
  c: 1.0
  init_scale: 0.1
