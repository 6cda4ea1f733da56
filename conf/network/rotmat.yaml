# As `paper`, with the attitude network fed vec(R) instead of Euler angles (no singularity).
defaults:
  - paper
  - _self_
attitude:
  features: rotmat
