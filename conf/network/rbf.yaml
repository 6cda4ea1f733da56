# Both disturbances by Gaussian radial basis functions with fixed Sobol centres, output weights
# adapted (quadnn/nn/rbf.py). Spread and width in feature units: position [x (m), v (m/s)],
# attitude [E(R) (rad), Omega (rad/s)].
position:
  architecture: rbf
  features: state
  centres: 64
  spread: 3.0
  width: 1.5
  gamma_w: 4.0
  kappa: 0.001
  W_max: 30.0
  c: 1.0
attitude:
  architecture: rbf
  features: euler
  centres: 64
  spread: 0.5
  width: 0.3
  gamma_w: 1.0
  kappa: 0.01
  W_max: 5.0
  c: 1.0
