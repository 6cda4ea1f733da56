name: figure8
# centre 2 m up (e3 points down), not figure8()'s default (the origin); the rest as its defaults
params: {center: [0.0, 0.0, -2.0], size: 2.0, period: 10.0, yaw: 0.0}
