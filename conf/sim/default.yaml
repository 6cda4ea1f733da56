duration: 25.0          # s  (restates quadnn.params.SimParams; a test keeps them equal)
rate: 500.0             # Hz (quadnn/simulation.py says why)
dt_internal: 0.002      # s, FMU internal step (one CF4 step per control period)
seed: 0
transient: 5.0          # s, excluded from the "after transient" metrics
max_position_error: 10.0
log_every: 1
start_on_trajectory: true   # v(0) = xd'(0); false: start at rest at xd(0)
x0_offset: [0.0, 0.0, 0.0]  # m, initial position minus xd(0)
compute_delay: 0.0      # s, from the measurements of a period to its command at the rotors (multiple of the plant step)
backend: eager          # eager (reference) | compiled (AOTInductor: ~1 min once, cached; with its loop in C ~100x faster for one vehicle)
