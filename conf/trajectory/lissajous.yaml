name: lissajous
params: {center: [0.0, 0.0, -2.0], amplitude: [2.0, 1.0, 0.5], frequency: [0.1, 0.2, 0.15], phase: [0.0, 0.0, 0.0]}
