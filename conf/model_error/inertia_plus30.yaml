# @package _global_
# The controller believes each principal inertia 30 % above the vehicle's
# (controller.model.J = 1.3 J): eq. Mc's feedforward and gyroscopic terms are off by that much.
controller:
  model:
    # element by element: a list-valued interpolation cannot be merged over the schema's null J
    J: ['${scale:${vehicle.J.0},1.3}', '${scale:${vehicle.J.1},1.3}', '${scale:${vehicle.J.2},1.3}']
