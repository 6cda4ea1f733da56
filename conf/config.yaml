# quadnn: one flight, composed from one option per group (schema: quadnn/config.py).
#   python experiments/fly.py                               # the defaults below
#   python experiments/fly.py controller=geometric wind=gusty sim.duration=10
#   python experiments/fly.py -m controller=geometric,adaptive wind.speed=0,4,8   # a grid
defaults:
  - config_schema
  - vehicle: paper
  - plant: fmu
  - controller: adaptive
  - network: paper
  - wind: paper
  - trajectory: figure8
  - sim: default
  - sensors: ideal        # conf/sensors/: what the vehicle measures with (ideal: nothing, the true state)
  - estimator: truth      # conf/estimator/: truth | complementary | ekf
  - _self_
  - sensing: null        # conf/sensing/: ideal | indoor | outdoor (sensors, estimator and delay together)
  - tunnel: null         # conf/tunnel/: the wind conditions of experiment=neural_fly
  - variant: null      # conf/variant/: a controller with its networks by one name (experiment=compare)
  - model_error: null  # conf/model_error/: what the controller believes wrong (experiment=robustness_model)
  - experiment: null   # presets in conf/experiment/, applied last
  - override hydra/launcher: local   # conf/hydra/launcher/: local (joblib), slurm (submitit)

name: flight
figures: true

hydra:
  job:
    chdir: false
    name: fly
  run:
    dir: outputs/${name}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    # experiments/fly.py replaces this with multirun/<experiment>-<hash of the command>, so that
    # re-running the same command resumes it and two sweeps never share a directory
    dir: multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
  callbacks:
    collect:
      _target_: quadnn.sweep.CollectCallback
