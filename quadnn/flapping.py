"""Hub constants of a hingeless (stiff) rotor from its centre-spring equivalent.

The FMU's flapping model (eqs. alpha, Mewind; docs/model.md section 2) tilts each disc
downwind by ``alpha = C_alpha |u_h|`` and adds the hub-spring moment ``(N_b/2) K_beta alpha``.
For a rotor with flap stiffness the centre-spring equivalent rotor gives both constants
(Padfield, *Helicopter Flight Dynamics*, 2nd ed. 2007, section 3.2.1; Johnson, *Helicopter
Theory*, 1980, ch. 5), at hover and to first order in the advance ratio ``mu = |u_h|/(Omega R)``:

- Lock number ``gamma = rho a c R^4 / I_beta``, stiffness number
  ``S_beta = 8 (lambda_beta^2 - 1) / gamma`` with the flap frequency ratio
  ``lambda_beta^2 = 1 + K_beta / (I_beta Omega^2)``, so ``K_beta = S_beta rho a c R^4 Omega^2 / 8``
  (the blade inertia cancels);
- the articulated rotor's longitudinal (back) flapping ``a_1s = 2 mu (4 theta_0/3 - lambda)``
  (untwisted blades, uniform inflow ``lambda``), of which the spring leaves the part in phase,
  ``a_1s / (1 + S_beta^2)``; the quadrature part (lateral flapping, ``S_beta a_1s / (1 + S_beta^2)``)
  is not modelled: its moments cancel between counter-rotating rotors.

So ``C_alpha = 2 (4 theta_0/3 - lambda) / (Omega R (1 + S_beta^2))``; ``S_beta = 0`` is the
articulated rotor (the ``paper`` vehicle's ``C_alpha = 0.002`` is that value, 0.00212, to the
digit it was given with). The pitch moment of the four rotors in a wind ``V`` is then
``4 (N_b/2) K_beta C_alpha V = rho a c R^4 Omega (4 theta_0/3 - lambda) V S_beta/(1 + S_beta^2)``,
largest at ``S_beta = 1``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from quadnn.params import ConfigError, Vehicle


class Hover(NamedTuple):
    C_T: float  # thrust coefficient T / (rho pi R^2 (Omega R)^2)
    inflow: float  # lambda, uniform inflow ratio
    omega: float  # rad/s, rotor speed


def hover(v: Vehicle) -> Hover:
    """Blade-element hover (``C_T = (sigma a/2)(theta_0/3 - lambda/2)``, ``lambda = sqrt(C_T/2)``;
    docs/model.md section 2) with each rotor carrying ``m g / 4``."""
    sigma = v.N_b * v.chord / (math.pi * v.r_p)
    k = sigma * v.C_la / 2
    # C_T = k (theta_0/3 - sqrt(C_T/2)/2) is a quadratic in s = sqrt(C_T): s^2 + (k/(2 sqrt 2)) s - k theta_0/3 = 0
    b = k / (2 * math.sqrt(2))
    s = (-b + math.sqrt(b * b + 4 * k * v.theta_0 / 3)) / 2
    C_T = s * s
    omega = math.sqrt(v.m * v.g / 4 / (C_T * v.rho * math.pi * v.r_p**2)) / v.r_p
    return Hover(C_T, math.sqrt(C_T / 2), omega)


def hingeless(v: Vehicle, S_beta: float) -> tuple[float, float]:
    """``(K_beta N m/rad, C_alpha rad/(m/s))`` of ``v``'s rotors with stiffness number ``S_beta``, at hover."""
    h = hover(v)
    K_beta = S_beta * v.rho * v.C_la * v.chord * v.r_p**4 * h.omega**2 / 8
    C_alpha = 2 * (4 * v.theta_0 / 3 - h.inflow) / (h.omega * v.r_p * (1 + S_beta**2))
    return K_beta, C_alpha


#: the largest thrust-to-weight ratio at ``omega_max`` that counts as a vehicle (racing quadrotors
#: reach ~10-15); beyond it the mass is not what the rotors were sized for (``vehicle.m = 1e-9``)
MAX_THRUST_TO_WEIGHT = 100.0


def check_flyable(v: Vehicle, prefix: str = "vehicle") -> Hover:
    """The vehicle's hover, after checking that it can fly: the derived quantities finite and
    positive, hover inside ``(omega_min, omega_max)``, and a thrust-to-weight ratio at ``omega_max``
    of at most :data:`MAX_THRUST_TO_WEIGHT`; else a ConfigError naming the keys."""
    try:
        h = hover(v)
    except (ValueError, ZeroDivisionError, OverflowError) as exc:
        raise ConfigError(
            f"{prefix}: the hover condition has no solution ({exc}); check m, r_p, chord, theta_0"
        ) from None
    if not all(math.isfinite(q) and q > 0 for q in h):
        raise ConfigError(f"{prefix}: hover gives C_T = {h.C_T:g}, lambda = {h.inflow:g}, omega = {h.omega:g} rad/s; "
                          "need finite and > 0 (check m, r_p, chord, theta_0, rho)")  # fmt: skip
    if not v.omega_min < h.omega < v.omega_max:
        raise ConfigError(
            f"{prefix}.m = {v.m:g} kg needs {h.omega:.4g} rad/s per rotor to hover, outside "
            f"{prefix}.omega_min..omega_max = ({v.omega_min:g}, {v.omega_max:g}) rad/s"
        )
    ratio = (v.omega_max / h.omega) ** 2
    if ratio > MAX_THRUST_TO_WEIGHT:
        raise ConfigError(
            f"{prefix}.m = {v.m:g} kg: the rotors give {ratio:.3g} times the weight at {prefix}.omega_max = "
            f"{v.omega_max:g} rad/s (allowed at most {MAX_THRUST_TO_WEIGHT:g}): not a vehicle these rotors lift"
        )
    return h
