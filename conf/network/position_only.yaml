# The ablation: the position network only (the paper's, position/mlp.yaml); the attitude slot is
# `architecture: none` (Delta2_bar = 0, quadnn/nn/zero.py), so the attitude loop is the plain
# geometric one.
defaults:
  - position: mlp
  - attitude: none
