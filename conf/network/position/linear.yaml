# Linear in the parameters on the features themselves (quadnn/nn/linear.py; Neural-Fly's online stage).
# The position network (i = 1), inputs [1, x, v]; `network/position=linear` swaps this one only.
architecture: linear
features: state
gamma_w: 2.0
kappa: 0.01
W_max: 30.0
c: 1.0
