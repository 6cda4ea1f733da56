# 6 m/s mean wind along e1 carrying frozen von Karman turbulence (quadnn/wind/frozen.py), 1.5 m/s
# per component, integral scale 10 m: each rotor meets its own eddies (the rotational components).
speed: 6.0
direction: 0.0
turbulence: none
gust: null
extra:
  - {kind: frozen_turbulence, sigma: 1.5, length: 10.0, spectrum: von_karman, modes: 32, advection: [6.0, 0.0, 0.0]}
