speed: 4.0
turbulence: none
gust: {amplitude: [0.0, 5.0, 0.0], start: 5.0, duration: 2.0}
