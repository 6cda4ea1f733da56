# @package _global_
# Latency margins (issue 29): per controller, the largest control latency (sim.compute_delay, from
# the measurements of a period to its command at the rotors, in plant steps of 2 ms) at which it
# flies every seed with a position RMSE at most twice its own ideal one (sim.compute_delay=0), by
# bisection (hydra/sweeper=bisect: quadnn/bisect.py). Exact state (sensing=ideal), so that the
# latency alone is measured; the paper scenario (12 s) on the Iris motors; 7 controllers x 3 seeds x (1
# baseline + 2 ends + <= 6 halvings) <= 189 jobs:
#   python experiments/margins.py            # both margins, the table and figure (README)
#   quadnn-fly -m experiment=margins_latency  # this search alone: <sweep dir>/margins.parquet
defaults:
  - override /wind: paper
  - override /vehicle: iris_motors
  - override /sensing: ideal
  - override /hydra/sweeper: bisect
name: margins_latency
figures: false
sim:
  # eager: each latency is a different command queue, so a different compiled graph (a compile per
  # controller and value); 12 s of flight keeps the eager search short (metrics after 4 s)
  backend: eager
  duration: 12.0
  transient: 4.0
  log_every: 0
hydra:
  sweeper:
    key: sim.compute_delay
    low: 0.0
    high: 0.1
    step: 0.002
    iterations: 6
    seeds: 3
    metric: rmse_ex
    factor: 2.0
    baseline: [sim.compute_delay=0]
    params:
      variant: geometric,geometric_integral,l1,adaptive_mlp,adaptive_deep,adaptive_rbf,adaptive_linear
