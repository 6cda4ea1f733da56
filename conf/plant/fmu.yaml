# The QuadrotorWind FMU with the full blade-element wind model.
fmu: null   # null: the package's FMU, built from fmu/ into the cache when missing or stale
fmi: 2      # which one: 2 (QuadrotorWind.fmu, FMI 2.0) or 3 (QuadrotorWind3.fmu, FMI 3.0, arrays)
aero: true
