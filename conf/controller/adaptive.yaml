# Geometric adaptive controller with two networks (the paper); networks from the `network` group.
name: adaptive
# gains: the defaults of quadnn.params.GeometricGains (Lee 2010); override e.g. controller.gains.kx=20
