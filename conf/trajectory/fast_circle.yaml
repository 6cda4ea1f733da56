# The robustness grid's fast circle: 1.5 m radius in 4 s (2.4 m/s, centripetal 3.7 m/s^2 = 0.38 g).
name: circle
params: {center: [0.0, 0.0, -2.0], radius: 1.5, period: 4.0, yaw: 0.0}
