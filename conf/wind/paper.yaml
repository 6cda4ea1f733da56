# The paper scenario's wind: 8 m/s mean along e1, light Dryden turbulence (MIL-F-8785C, 10 m),
# and a 3 m/s 1-cos gust across the track at t = 12 s.
speed: 8.0             # not WindConf's default (0: calm), the paper scenario's
direction: 0.0
turbulence: light      # not WindConf's default (none)
turbulence_spec: mil-f-8785c
altitude: 10.0
gust: {amplitude: [0.0, 3.0, 0.0], start: 12.0, duration: 2.0}   # WindConf's default: no gust
extra: []
