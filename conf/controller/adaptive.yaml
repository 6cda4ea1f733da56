# Geometric adaptive controller with two networks (the paper); networks from the `network` group.
name: adaptive
gains: {kx: 16.0, kv: 5.6, kR: 8.81, kOmega: 2.54}  # Lee 2010
