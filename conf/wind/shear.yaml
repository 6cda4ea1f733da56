# Boundary-layer shear, MIL-HDBK-1797's low-altitude log profile (quadnn/wind/shear.py): 8 m/s at
# 20 ft (6.1 m) toward e1 over roughness z0 = 0.15 ft; the inertial origin 0.5 m above the ground.
# The mean wind comes from the profile alone (speed 0).
speed: 0.0
direction: 0.0
turbulence: none
gust: null
extra:
  - {kind: shear, u_ref: 8.0, h_ref: 6.096, profile: log, z0: 0.04572, direction: 0.0, h_origin: 0.5}
