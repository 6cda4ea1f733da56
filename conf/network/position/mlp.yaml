# The paper's network (quadnn/nn/adaptive.py): one hidden layer of 10 sigmoid units.
# The position network (i = 1), inputs [1, x, v]; `network/position=mlp` swaps this one only.
architecture: mlp
activation: sigmoid
hidden: 10
features: state
gamma_w: 4.0
gamma_v: 0.2
kappa: 0.001
W_max: 12.8         # |Delta1_bar| <= W_max sqrt(hidden + 1) = 42.5 N = m g (quadnn/params.py)
V_max: 30.0
c: 1.0           # c1 < sqrt(k_x/m) = sqrt(controller.gains.kx_per_kg) = 4 (eq. c10)
init_scale: 0.1
