name: helix
params: {center: [0.0, 0.0, -1.0], radius: 1.5, period: 8.0, climb_rate: 0.2, yaw: 0.0}
