# Every layer adapted (quadnn/nn/deep.py; Patil et al. 2022): two hidden layers of 8 sigmoid units.
# The position network (i = 1), inputs [1, x, v]; `network/position=deep` swaps this one only.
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
