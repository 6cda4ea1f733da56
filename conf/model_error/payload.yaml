# @package _global_
# A payload of 25 % of the vehicle's mass picked up at t = 10 s (m -> 1.25 m, at the centre of
# mass: the inertia is unchanged); the controller keeps its own model of the mass (quadnn.events).
events:
  - t: 10.0
    set: {m: '${scale:${vehicle.m},1.25}'}
