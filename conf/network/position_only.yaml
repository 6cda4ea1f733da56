# The ablation: the position network only. `position` takes the defaults of quadnn.params
# (POSITION_NET, the same as conf/network/paper.yaml's); the attitude slot is `architecture: none`
# (Delta2_bar = 0, quadnn/nn/zero.py), so the attitude loop is the plain geometric one.
position: {}
attitude:
  architecture: none
  features: euler
  c: 1.0
