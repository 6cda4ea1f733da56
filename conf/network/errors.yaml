# As `paper`, with tracking errors as inputs: [1, e_x, e_v] and [1, e_R, e_Omega].
defaults:
  - paper
  - _self_
position:
  features: errors
attitude:
  features: attitude_errors
