# A recorded profile (columns t, vw_1, vw_2, vw_3) summed with light turbulence.
speed: 0.0
turbulence: light
gust: null
extra:
  - {kind: csv, path: experiments/data/wind_profile.csv}  # relative paths: from the repository root
