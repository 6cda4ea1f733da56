name: figure8
params: {center: [0.0, 0.0, -2.0], size: 2.0, period: 10.0, yaw: 0.0}
