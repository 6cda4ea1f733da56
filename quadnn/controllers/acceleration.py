"""The acceleration in ``dA``, ``ddA``: the controller's model, or the one measured over the last period.

``Omega_c`` is by definition the rate of ``R_c`` (``hat(Omega_c) = R_c^T dR_c/dt``), and ``R_c``
follows ``A``, whose derivative holds the vehicle's acceleration ``dv``. Lee 2010 (and the
paper) take ``dv`` from the controller's simplified model ``m dv = m g e3 - f R e3 - Delta1_bar``
(eq. E1). Against the plant, that is off by ``(Delta1_bar - Delta_1)/m`` (1.5 m/s^2 at 8 m/s
before any estimate), ``Omega_c`` is then not the rate of ``R_c``, and the attitude network learns
the difference instead of ``Delta_2`` (issue 11: relative RMS 1.19 at hover in 8 m/s wind over 10 s).

``acceleration = "measured"`` (the default, ``controller.acceleration``) replaces the model's
disturbance in ``dv`` by the one the last period shows, what an accelerometer gives::

    Delta1_m = m g e3 - f_prev (R_prev e3 + R e3)/2 - m (v - v_prev)/dt

with ``f_prev`` the collective thrust of the rotor speeds the allocation gave last period, in
the controller's thrust model (``C'_T sum omega_j^2``; :func:`delivered`), its direction averaged
over the period. It is the disturbance at the middle of the period, so ``dv`` lags by ``dt/2``.
Unsaturated that thrust is the commanded ``f``. Under saturation the commanded ``f`` would put the
thrust the rotors did not deliver into ``Delta1_m``, and from there into ``dA``, ``Omega_c`` and
the moment command. That is a loop through the allocation: on the 0.7x-mass vehicle starting a
0.38 g circle, seeds that the geometric controller flew stayed saturated for seconds and flipped
under the adaptive one (issue 11 item 7, 5 seeds). A flight stack knows its mixer's output; so
does this controller. ``A`` itself keeps the
estimate ``Delta1_bar``: only the derivatives, which must describe the actual closed loop, use
the measurement. In the first period there is none and the model is used.

``acceleration = "accelerometer"`` takes ``dv`` from the flight computer's estimate of the inertial
acceleration (the rotated, bias-corrected accelerometer: :mod:`quadnn.estimators`; with the
``truth`` estimator the FMU's ``der(v)``) instead of differencing the velocity::

    Delta1_m = m g e3 - f_prev R e3 - m a_hat

sampled at ``t_k`` with the rotors still on the last command (no ``dt/2`` lag); the period writes
``a_hat`` into :attr:`Previous.a` before the law runs (:func:`with_acceleration`). ``ddA`` takes the
rate of ``Delta1_m`` (difference quotient, low-passed: :data:`RATE_FILTER`) and
``d^2 Delta1_bar/dt^2`` (difference quotient of the estimate's rates, low-passed the same way:
:func:`estimate_second_rate`). Measured against finite
differences of the logged ``R_c`` and ``Omega_c`` in tests/test_estimates.py.
"""

from __future__ import annotations

from typing import NamedTuple

import torch
from torch import Tensor

from quadnn.params import ACCELERATIONS as ACCELERATIONS  # the dv laws this module implements

#: s, time constant of the first-order low-pass on the measured disturbance's rate (the jerk in
#: ddA). Unfiltered, that rate is a second difference of v at the control period, and under
#: rotor saturation it closes a loop with a gain of order 1/dt (measured when the commanded
#: thrust was subtracted: the rotors saturated twice as often and round-off grew to 1e-4 m
#: between a batch and a single run, tests/test_closed_loop.py). 20 ms keeps dOmega_c within
#: 3 % of the rate of Omega_c in steady wind (tests/test_estimates.py; 0.03 % unfiltered).
RATE_FILTER = 0.02


class Measured(NamedTuple):
    """What :func:`~quadnn.controllers.geometric.geometric_control` reads for ``dA``, ``ddA``."""

    D: Tensor  # (B, 3) N, Delta1_m: the disturbance in dv
    dD: Tensor  # (B, 3) N/s, its rate (the jerk in ddA)
    dD1_prev: Tensor  # (B, 3) N/s, the rate of Delta1_bar one period ago ...
    ddD1_prev: Tensor  # (B, 3) N/s^2, ... and its second rate then (low-passed) ...
    dt: Tensor  # s ...
    ready: Tensor  # (B, 1) bool ... so that ddA holds d^2 Delta1_bar/dt^2 (estimate_second_rate)


class Previous(NamedTuple):
    """What the last period leaves for the measurement, per vehicle."""

    v: Tensor  # (B, 3) m/s
    f: Tensor  # (B, 1) N, the collective thrust: commanded (advance), then as allocated (delivered)
    Re3: Tensor  # (B, 3), R e3
    D: Tensor  # (B, 3) N, the disturbance measured then
    dD: Tensor  # (B, 3) N/s, its rate, low-passed (RATE_FILTER)
    dD1: Tensor  # (B, 3) N/s, the rate of Delta1_bar then
    ddD1: Tensor  # (B, 3) N/s^2, its second rate then, low-passed (estimate_second_rate)
    valid: Tensor  # (B, 1): periods flown so far, counted to 2
    a: Tensor  # (B, 3) m/s^2, the acceleration the flight computer measured at t_k ("accelerometer"; else unused)


def initial(batch: int) -> Previous:
    z = torch.zeros(batch, 3, dtype=torch.float64)
    z1 = torch.zeros(batch, 1, dtype=torch.float64)
    return Previous(z, z1, z.clone(), z.clone(), z.clone(), z.clone(), z.clone(), z1.clone(), z.clone())


def measured_disturbance(
    prev: Previous, v: Tensor, R: Tensor, m: Tensor, g: Tensor, dt: Tensor, model: Tensor,
    accelerometer: bool = False,
) -> Measured:  # fmt: skip
    """``Delta1_m (B, 3)`` N from the last period (formula above; ``model`` where there was none)
    and its rate, N/s: the difference quotient of the last two, low-passed (zero until there are two).
    ``accelerometer``: from ``prev.a``, the measured acceleration, rather than the velocity's change."""
    if accelerometer:
        D = -prev.f * R[..., 2] - m * prev.a
    else:
        D = -0.5 * prev.f * (prev.Re3 + R[..., 2]) - m * (v - prev.v) / dt
    D = torch.cat([D[..., :2], D[..., 2:] + m * g], -1)
    D = torch.where(prev.valid > 0, D, model)
    alpha = -torch.expm1(-dt / RATE_FILTER)
    dD = torch.where(prev.valid > 1, prev.dD + alpha * ((D - prev.D) / dt - prev.dD), torch.zeros_like(D))
    return Measured(D, dD, prev.dD1, prev.ddD1, dt, prev.valid > 1)


def estimate_second_rate(meas: Measured, dD1: Tensor) -> Tensor:
    """``d^2 Delta1_bar/dt^2 (B, 3)`` N/s^2: the difference quotient of the estimate's rates
    ``dD1``, low-passed like the measured disturbance's rate (:data:`RATE_FILTER`); zero until
    there are two. ``dD1`` holds the measured acceleration (the network's input rate), so the
    raw quotient is a second difference of ``v``: under rotor saturation it chattered the
    commanded angular acceleration at the control period (period-2 swings of ``dOmega_c`` of
    +-10 rad/s^2 on the 0.7x-mass fast circle in severe turbulence, the rotors then saturating
    in turn until the thrust command crossed zero and the vehicle flipped; issue 11 item 7)."""
    alpha = -torch.expm1(-meas.dt / RATE_FILTER)
    quotient = (dD1 - meas.dD1_prev) / meas.dt
    return torch.where(meas.ready, meas.ddD1_prev + alpha * (quotient - meas.ddD1_prev), torch.zeros_like(dD1))


def advance(prev: Previous, v: Tensor, f: Tensor, R: Tensor, meas: Measured, dD1: Tensor, ddD1: Tensor) -> Previous:
    """The state the next period measures against: this period's ``v``, ``f``, ``R e3``, the
    measurement ``meas``, ``Delta1_bar``'s rate and its second rate as ``ddA`` took it
    (:func:`estimate_second_rate`; copies: the inputs may be views of a buffer the plant overwrites)."""
    valid = (prev.valid + 1).clamp_max(2.0)
    return Previous(v.clone(), f.unsqueeze(-1), R[..., 2].clone(), meas.D, meas.dD, dD1, ddD1, valid, prev.a)


def delivered(prev: Previous, thrust: Tensor) -> Previous:
    """``prev`` with the collective thrust the allocation delivered, ``thrust (B,)`` N, in place of
    the commanded one: the measurement of the next period subtracts what the rotors were given."""
    return prev._replace(f=thrust.unsqueeze(-1))


def with_acceleration(prev: Previous, a: Tensor) -> Previous:
    """``prev`` with the acceleration ``a (B, 3)`` m/s^2 the flight computer measured this period."""
    return prev._replace(a=a)
