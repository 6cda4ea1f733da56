# @package _global_
# A two-second flight per job, for trying launchers and the collection quickly.
defaults:
  - override /sim: short
name: smoke
figures: false
