# The FMU with its aerodynamic effects off: the plant equals the controller's model (eqs. E3, E4).
fmu: null
aero: false
