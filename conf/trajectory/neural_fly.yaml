# Neural-Fly's wind-tunnel trajectory (O'Connell et al., Science Robotics 2022): the vertical
# figure-eight x = 1.25 sin t, z = 0.75 sin 2t (m, s; y = 0), about the point 2 m up (e3 points
# down, so "z up" is -x_3: amplitude -0.75 on e3). Frequencies in Hz: 1/(2 pi) and 2/(2 pi).
name: lissajous
params:
  center: [0.0, 0.0, -2.0]
  amplitude: [1.25, 0.0, -0.75]
  frequency: [0.15915494309189535, 0.0, 0.3183098861837907]
  phase: [0.0, 0.0, 0.0]
