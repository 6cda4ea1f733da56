# The QuadrotorWind FMU with the full blade-element wind model.
fmu: null   # null: build/QuadrotorWind.fmu, built from fmu/ when missing or stale
aero: true
