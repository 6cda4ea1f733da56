defaults:
  - default
  - _self_
duration: 2.0
transient: 1.0
