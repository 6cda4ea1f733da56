# @package _global_
# The controller believes each principal inertia 30 % below the vehicle's
# (controller.model.J = 0.7 J): eq. Mc's feedforward and gyroscopic terms are off by that much.
controller:
  model:
    # element by element: a list-valued interpolation cannot be merged over the schema's null J
    J: ['${scale:${vehicle.J.0},0.7}', '${scale:${vehicle.J.1},0.7}', '${scale:${vehicle.J.2},0.7}']
