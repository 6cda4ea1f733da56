# @package _global_
# The figure-eight of the paper scenario met by a travelling gust front at 8 s (conf/wind/front.yaml).
defaults:
  - override /wind: front
  - override /trajectory: figure8
  - override /sim: default
name: gust_front
