name: hover
params: {position: [0.0, 0.0, -2.0], yaw: 0.0}
