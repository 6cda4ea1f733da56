"""What the controller believes of the vehicle: its own model, never values read back from the plant.

The controller's law (eqs. A, Mc) reads the mass and inertia; the allocation (eqs. E3, E4) reads
the rotor arm, ``C'_T`` and ``C_TQ``. :func:`believed` takes them from the vehicle's config, with
:class:`quadnn.params.ControllerModel`'s overrides, so a mismatch is an override
(``vehicle.m=5.0 controller.model.m=4.34``) and a timed event (quadnn.events) changes the plant
only.
"""

from __future__ import annotations

import dataclasses
import math

from quadnn.params import ControllerModel, Vehicle

__all__ = ["believed", "rotor_constants"]


def rotor_constants(v: Vehicle) -> tuple[float, float]:
    """``(C'_T N s^2/rad^2, C_TQ m)`` of ``v``'s rotors from the hover closed form (docs/model.md
    section 2): ``C'_T = C_T rho pi r_p^2 r_p^2`` and ``C_TQ = r_p (C_T lambda + C_D0 sigma/8) / C_T``,
    in the operations' order of ``qw_derive`` (fmu/src/quadrotor.c), so they equal the FMU's
    ``C_T_prime`` and ``C_TQ`` to the bit (tests/test_controller_model.py)."""
    s = v.N_b * v.chord / (math.pi * v.r_p)
    Ap = math.pi * v.r_p * v.r_p
    c = 0.5 * s * v.C_la
    lam = (-0.5 * c + math.sqrt(0.25 * c * c + 8.0 * c * v.theta_0 / 3.0)) / 4.0
    CT_hover = 2.0 * lam * lam
    CT_prime = CT_hover * v.rho * Ap * v.r_p * v.r_p
    C_TQ = v.r_p * (CT_hover * lam + v.C_D0 * s / 8.0) / CT_hover
    return CT_prime, C_TQ


def believed(v: Vehicle, model: ControllerModel) -> tuple[Vehicle, float, float]:
    """The vehicle the controller flies for (``v`` with ``model``'s ``m``, ``J``, ``d_h``) and the
    allocation's ``C'_T``, ``C_TQ`` (``model``'s, or :func:`rotor_constants` of ``v``)."""
    given = {k: getattr(model, k) for k in ("m", "J", "d_h") if getattr(model, k) is not None}
    mine = dataclasses.replace(v, **given) if given else v
    CT, CTQ = rotor_constants(v)
    return (mine, CT if model.C_T_prime is None else model.C_T_prime, CTQ if model.C_TQ is None else model.C_TQ)
