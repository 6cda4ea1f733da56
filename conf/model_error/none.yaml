# @package _global_
# No model error: the controller knows the vehicle (the reference cell of experiment=robustness_model).
