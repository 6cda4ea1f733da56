# A travelling gust front (quadnn/wind/front.py): a 5 m/s surge toward -e1 with a 2 m/s updraft at
# its head, a 1-cos ramp 3 m long, moving at 6 m/s along -e1; its leading edge passes the origin at
# t = 8 s, so a vehicle heading e1 meets it with its front rotor first. Over 4 m/s of calm mean wind.
speed: 4.0
direction: 0.0
turbulence: none
gust: null
extra:
  - {kind: gust_front, amplitude: [-5.0, 0.0, -2.0], speed: 6.0, travel: [-1.0, 0.0, 0.0], start: 8.0, length: 3.0}
