# @package _global_
# The controller believes the vehicle 30 % heavier than it is (controller.model.m = 1.3 m);
# the vehicle itself is the chosen preset. In hover eq. A then asks for 1.3x the weight.
controller:
  model:
    m: ${scale:${vehicle.m},1.3}
