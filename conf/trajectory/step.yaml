name: step
params: {start: [0.0, 0.0, -2.0], end: [1.0, 0.5, -2.5], t_step: 2.0, yaw: 0.0}
