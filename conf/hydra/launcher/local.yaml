# Local parallel jobs with Hydra's joblib launcher; each job uses one torch thread.
defaults:
  - joblib
n_jobs: 2      # parallel jobs (this machine has 2 cores); -1: all cores
batch_size: 1
