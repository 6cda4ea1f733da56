"""The compiled backend (``sim.backend=compiled``), in one place.

- :mod:`quadnn.compiled.aot`: the control period (quadnn.period) exported with ``torch.export`` and
  compiled by AOTInductor into a shared library, cached per structure;
- :mod:`quadnn.compiled.batchlast`: the exported graph rewritten with the vehicles on the last
  axis, so Inductor's loops run along them with full vector lanes;
- :mod:`quadnn.compiled.native_loop`: the flight loop in C (``csrc/loop1.c``), calling the
  artifact and the FMU's batch step without Python between periods;
- :mod:`quadnn.compiled.loop1`: ``csrc/loop1.c`` loaded, and the wind field's airframe geometry
  written there once for both loops;
- :mod:`quadnn.compiled.clib`: the package's small C sources (``csrc/``: the loop, the frozen
  turbulence's mode sum, the IMU's bias recursion) compiled on first use and loaded with ctypes.

The eager period is the reference; every path here is tested equal to it (to the bit, or to the
stated round-off).
"""
