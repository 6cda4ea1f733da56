# @package _global_
# Tune the position network's adaptation gains for minimum RMSE on the paper scenario.
# Optional: pip install -c constraints.txt -e '.[optuna]'   (hydra-optuna-sweeper==1.3.0)
#   python experiments/fly.py -m experiment=optuna_gains
defaults:
  - override /controller: adaptive
  - override /wind: paper
  - override /hydra/sweeper: optuna
name: optuna_gains
figures: false
hydra:
  sweeper:
    direction: minimize
    study_name: quadnn_gains
    n_trials: 20
    n_jobs: 2
    sampler:
      seed: 0
    params:
      network.position.gamma_w: tag(log, interval(0.3, 6.0))
      network.position.gamma_v: tag(log, interval(0.01, 1.0))
      network.position.kappa: tag(log, interval(0.001, 0.1))
