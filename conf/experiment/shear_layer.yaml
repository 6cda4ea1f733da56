# @package _global_
# Climbing through the boundary layer: a helix from 1.5 m to 6.5 m above ground (25 s) in the
# log-profile shear of conf/wind/shear.yaml, whose wind grows from 5.7 to 8.1 m/s on the way up.
defaults:
  - override /wind: shear
  - override /trajectory: helix
  - override /sim: default
name: shear_layer
