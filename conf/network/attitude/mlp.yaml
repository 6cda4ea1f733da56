# The paper's network (quadnn/nn/adaptive.py): one hidden layer of 10 sigmoid units.
# The attitude network (i = 2), inputs [1, E(R), Omega]; `network/attitude=mlp` swaps this one only.
architecture: mlp
activation: sigmoid
hidden: 10
features: euler
gamma_w: 1.0
gamma_v: 0.25
kappa: 0.01
W_max: 0.3          # |Delta2_bar| <= 1.0 N m
V_max: 30.0
c: 1.0           # c2 < sqrt(kR lambda_m(J)) / lambda_M(J) = 6.2 (eq. c20)
init_scale: 0.1
