# @package _global_
# Neural-Fly's time-varying condition: 8.5 + 2.4 sin t m/s (the sinusoid at 1/(2 pi) Hz on e2)
wind:
  speed: 8.5
  direction: 90.0
  turbulence: none
  gust: null
  extra: [{kind: sinusoid, amplitude: [0.0, 2.4, 0.0], frequency: [0.0, 0.15915494309189535, 0.0]}]
