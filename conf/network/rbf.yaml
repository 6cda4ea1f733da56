# Both disturbances by Gaussian radial basis functions with fixed Sobol centres, output weights
# adapted (quadnn/nn/rbf.py). Spread and width in feature units: position [x (m), v (m/s)],
# attitude [E(R) (rad), Omega (rad/s)].
defaults:
  - position: rbf
  - attitude: rbf
