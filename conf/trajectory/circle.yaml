name: circle
params: {center: [0.0, 0.0, -2.0], radius: 1.5, period: 8.0, yaw: 0.0}
