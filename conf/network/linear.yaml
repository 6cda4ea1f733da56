# Both disturbances linear in the parameters on a fixed basis, the features themselves
# (quadnn/nn/linear.py; Neural-Fly's online stage): Delta_bar_i = W_i^T [1, features].
defaults:
  - position: linear
  - attitude: linear
