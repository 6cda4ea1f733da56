# Both disturbances linear in the parameters on a fixed basis, the features themselves
# (quadnn/nn/linear.py; Neural-Fly's online stage): Delta_bar_i = W_i^T [1, features].
position:
  architecture: linear
  features: state
  gamma_w: 2.0
  kappa: 0.01
  W_max: 30.0
  c: 1.0
attitude:
  architecture: linear
  features: euler
  gamma_w: 1.0
  kappa: 0.01
  W_max: 5.0
  c: 1.0
