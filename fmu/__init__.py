"""The QuadrotorWind FMU: its variable table (``variables``) and build script (``build``), shipped as ``quadnn.fmu``."""
