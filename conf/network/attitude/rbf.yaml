# Gaussian radial basis functions with fixed Sobol centres, output weights adapted (quadnn/nn/rbf.py).
# The attitude network (i = 2), inputs [1, E(R), Omega]; `network/attitude=rbf` swaps this one only.
architecture: rbf
features: euler
centres: 64
spread: 0.5
width: 0.3
gamma_w: 1.0
kappa: 0.01
W_max: 5.0
c: 1.0
