defaults:
  - default
  - _self_
duration: 1.0
transient: 0.5
