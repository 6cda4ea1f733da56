speed: 8.0
direction: 0.0
turbulence: none
gust: null
