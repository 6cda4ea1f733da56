# Every layer adapted (quadnn/nn/deep.py; Patil et al. 2022): two hidden layers of 8 sigmoid units.
# The attitude network (i = 2), inputs [1, E(R), Omega]; `network/attitude=deep` swaps this one only.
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
