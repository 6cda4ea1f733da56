# @package _global_
# The controller believes the vehicle 30 % lighter than it is (controller.model.m = 0.7 m);
# the vehicle itself is the chosen preset. In hover eq. A then asks for 0.7x the weight.
controller:
  model:
    m: ${scale:${vehicle.m},0.7}
