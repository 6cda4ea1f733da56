# @package _global_
# Neural-Fly's wind condition of 12.1 m/s (conf/experiment/neural_fly.yaml: why along e2)
wind:
  speed: 12.1
  direction: 90.0
  turbulence: none
  gust: null
  extra: []
