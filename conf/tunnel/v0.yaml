# @package _global_
# Neural-Fly's wind condition of 0 m/s (conf/experiment/neural_fly.yaml: why along e2)
wind:
  speed: 0
  direction: 90.0
  turbulence: none
  gust: null
  extra: []
