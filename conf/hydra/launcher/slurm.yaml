# Slurm through submitit: one CPU per job (the loop is single-threaded). Set partition/account:
#   python experiments/fly.py -m experiment=paper_wind hydra/launcher=slurm hydra.launcher.partition=cpu
defaults:
  - submitit_slurm
timeout_min: 60
cpus_per_task: 1
mem_gb: 4
tasks_per_node: 1
nodes: 1
array_parallelism: 64
