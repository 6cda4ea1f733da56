speed: 0.0
turbulence: none
gust: null
