# A recorded profile (columns t, vw_1, vw_2, vw_3) summed with light turbulence.
speed: 0.0
turbulence: light
gust: null
extra:
  - {kind: csv, path: wind_profile.csv}  # relative: from the cwd, else the package's quadnn/data/
