# The paper's networks: [1, x, v] (position) and [1, E(R), Omega] (attitude), sigmoid, 10 hidden
# (position/mlp.yaml, attitude/mlp.yaml). They restate the defaults of quadnn.params (POSITION_NET,
# ATTITUDE_NET; a test keeps them equal). Gains chosen by a scan on the paper scenario
# (docs/choices.md: adaptation gains). Swap one network with one override: network/position=rbf.
defaults:
  - position: mlp
  - attitude: mlp
