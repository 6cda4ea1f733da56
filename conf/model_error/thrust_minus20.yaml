# @package _global_
# Every rotor makes 20 % less thrust (and reaction torque) than the controller's allocation,
# computed from the blade geometry (quadnn.controllers.model.rotor_constants), believes: the
# vehicle's rotor efficiencies eta_j = 0.8 from t = 0, so the true C'_T is 0.8 of the believed one
# at the same C_TQ.
vehicle:
  eta: [0.8, 0.8, 0.8, 0.8]
