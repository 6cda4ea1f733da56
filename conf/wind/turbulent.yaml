speed: 8.0
direction: 0.0
turbulence: moderate
gust: null
