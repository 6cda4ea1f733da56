# No attitude network: Delta2_bar = 0 (quadnn/nn/zero.py), the plain geometric attitude loop (the ablation).
architecture: none
features: euler
c: 1.0
