# @package _global_
# A published real-flight scenario (issue 29): Neural-Fly's wind-tunnel flights (O'Connell et al.,
# "Neural-Fly enables rapid learning for agile flight in strong winds", Science Robotics 2022).
#   quadnn-fly -m experiment=neural_fly          # 7 controllers x 5 winds x 5 seeds = 175 jobs
#   python experiments/neural_fly.py             # the same grid, its table and figure (README)
# - trajectory: their vertical figure-eight x = 1.25 sin t, z = 0.75 sin 2t (conf/trajectory/neural_fly.yaml);
# - winds (conf/tunnel/): their conditions 0, 4.2, 8.5 and 12.1 m/s and 8.5 + 2.4 sin t m/s. ASSUMED:
#   the fan array blows along e2, normal to the plane of the figure-eight (the drone flies in a
#   vertical plane facing the fans), laminar (turbulence none);
# - vehicle: conf/vehicle/neural_fly.yaml (a vehicle of that class, scaled from the paper's, with the
#   Iris motors: an assumption, stated there); attitude gains scaled with its inertia so that the
#   attitude loop keeps the paper airframe's poles (kR, kOmega x J / J_paper = 0.2415);
# - sensing: indoor (motion capture + ADIS16448 IMU, EKF, 2 ms delay), as in a wind tunnel;
# - metric: mean_ex, the mean position error over t >= sim.transient (5 s, the first lap's
#   adaptation excluded), to be read next to the published mean errors of their flights.
defaults:
  - override /vehicle: neural_fly
  - override /trajectory: neural_fly
  - override /sensing: indoor
  - override /tunnel: v8_5
name: neural_fly
figures: false
controller:
  gains: {kR: 2.128, kOmega: 0.6134}
sim:
  duration: 25.0
  transient: 5.0
  backend: compiled
  log_every: 25   # 20 Hz time series: the estimator's error (est_rmse_x) is computed from them
hydra:
  sweeper:
    params:
      variant: geometric,geometric_integral,l1,adaptive_mlp,adaptive_deep,adaptive_rbf,adaptive_linear
      tunnel: v0,v4_2,v8_5,v12_1,v8_5_sin
      sim.seed: range(0,5)
