# Gaussian radial basis functions with fixed Sobol centres, output weights adapted (quadnn/nn/rbf.py).
# The position network (i = 1), inputs [1, x, v]; `network/position=rbf` swaps this one only.
architecture: rbf
features: state
centres: 64
spread: 3.0
width: 1.5
gamma_w: 4.0
kappa: 0.001
W_max: 30.0
c: 1.0
