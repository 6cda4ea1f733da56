# Linear in the parameters on the features themselves (quadnn/nn/linear.py; Neural-Fly's online stage).
# The attitude network (i = 2), inputs [1, E(R), Omega]; `network/attitude=linear` swaps this one only.
architecture: linear
features: euler
gamma_w: 1.0
kappa: 0.01
W_max: 5.0
c: 1.0
