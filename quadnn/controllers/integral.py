"""Geometric PID on SE(3): the geometric controller with integral terms (Goodarzi, Lee & Lee 2015).

The integral errors are those of Goodarzi, Lee & Lee, "Geometric nonlinear PID control of a
quadrotor UAV on SE(3)" (ECC 2013; J. Dyn. Sys. Meas. Control 2015), as in the FDCL
``uav_geometric_control`` code:

- ``e_Ix = int (e_v + c1 e_x) dt``, entering eq. A as ``- k_Ix e_Ix``;
- ``e_IR = int (e_Omega + c2 e_R) dt``, entering eq. Mc as ``- k_IR e_IR``.

Both enter :func:`~quadnn.controllers.geometric.geometric_control` the way the adaptive
controller's estimates do: ``Delta1_bar = -k_Ix e_Ix``, ``Delta2_bar = -k_IR e_IR`` (so they are
logged, and compared with the true disturbance, in the same columns), and the rate of the
position term, ``-k_Ix de_Ix/dt``, enters ``dA`` and ``ddA`` like ``dDelta1_bar/dt``.

Choices written down (the papers are silent or differ): the integrators are explicit Euler steps
of the control period (FDCL: trapezoidal; the difference is O(dt) in a slow state); anti-windup
clamps each component of the integral *term* to ``max_force_per_kg m`` N and ``max_moment`` N m
(Goodarzi's saturation ``sat_sigma`` of the integral state, here expressed as the largest
force and moment the integrator may command), and a component held at its clamp stops
integrating outward.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import torch
from torch import Tensor

from quadnn import tree
from quadnn.controllers.geometric import AccelState, GeometricController, GeometricParams, geometric_control
from quadnn.controllers.protocol import ControlOutput
from quadnn.params import GeometricGains
from quadnn.ranges import check_fields, num
from quadnn.tree import PyTree


@dataclass(frozen=True)
class IntegralOptions:
    """``controller.options`` of ``geometric_integral``; defaults chosen in docs/choices.md ("Baselines' defaults")."""

    ki_x_per_kg: float = num(8.0, ge=0)  # 1/s^3: k_Ix = ki_x_per_kg m, N/(m s)
    c1: float = num(2.0, gt=0)  # 1/s, e_Ix = int (e_v + c1 e_x)
    ki_R: float = num(1.0, ge=0)  # N m/(rad s)
    c2: float = num(1.0, gt=0)  # 1/s, e_IR = int (e_Omega + c2 e_R)
    max_force_per_kg: float = num(5.0, gt=0)  # N/kg: |k_Ix e_Ix| <= max_force_per_kg m per axis (anti-windup)
    max_moment: float = num(0.5, gt=0)  # N m: |k_IR e_IR| <= max_moment per axis (anti-windup)

    def validate(self, prefix: str) -> None:
        check_fields(self, prefix)


class IntegralParams(NamedTuple):
    geometric: GeometricParams
    options: PyTree  # IntegralOptions with its fields as 0-d tensors (tree.tensors)
    dt: Tensor  # s


class IntegralState(NamedTuple):
    eIx: Tensor  # (B, 3) m: int (e_v + c1 e_x) dt
    eIR: Tensor  # (B, 3) rad: int (e_Omega + c2 e_R) dt
    accel: AccelState  # the measured acceleration's state (GeometricController.acceleration_state)


def clamped_step(e: Tensor, rate: Tensor, dt: Tensor, limit: Tensor) -> tuple[Tensor, Tensor]:
    """One Euler step of an integrator clamped to ``|e_i| <= limit`` per component, and the rate
    that was integrated (zero where the state sits on its clamp and the rate points outward)."""
    held = (e.abs() >= limit) & (e * rate > 0)
    rate = torch.where(held, torch.zeros_like(rate), rate)
    return torch.maximum(torch.minimum(e + dt * rate, limit), -limit), rate


class IntegralController(GeometricController):
    """``geometric_integral``: :class:`GeometricController` plus the integral terms above."""

    name = "geometric_integral"

    def __init__(
        self, m: float, J: Sequence[float], g: float, gains: GeometricGains | None, options: IntegralOptions,
        acceleration: str = "measured",
    ) -> None:  # fmt: skip
        super().__init__(m, J, g, gains, acceleration)
        self.options = options

    def parameters(self, dt: float) -> IntegralParams:
        return IntegralParams(self.geometric_parameters(dt), tree.tensors(self.options), tree.tensors(float(dt)))

    def initial_state(self, seeds: Sequence[int]) -> IntegralState:
        z = torch.zeros(len(seeds), 3, dtype=torch.float64)
        return IntegralState(z, z.clone(), self.acceleration_state(len(seeds)))

    def law(
        self, x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, xd: Tensor, b1d: Tensor, state: IntegralState,
        p: IntegralParams,
    ) -> tuple[ControlOutput, IntegralState]:  # fmt: skip
        o, m = p.options, p.geometric.m
        kIx = o.ki_x_per_kg * m
        # the integrator's bound, from the bound on its term (ki = 0: the term is zero anyway)
        lim_x = o.max_force_per_kg * m / kIx.clamp_min(1e-300)
        lim_R = o.max_moment / o.ki_R.clamp_min(1e-300)
        sx = (v - xd[..., 1, :]) + o.c1 * (x - xd[..., 0, :])  # e_v + c1 e_x
        eIx, dIx = clamped_step(state.eIx, sx, p.dt, lim_x)
        D1 = -kIx * state.eIx
        dD1 = -kIx * dIx  # the rate of the integral term: it enters dA like dDelta1_bar/dt
        D2 = -o.ki_R * state.eIR
        meas = self.measured(state.accel, v, R, p.geometric, D1)
        out = geometric_control(x, v, R, Omega, xd, b1d, p.geometric, D1, D2, lambda dv: dD1, meas)
        eIR, _ = clamped_step(state.eIR, out.eOmega + o.c2 * out.eR, p.dt, lim_R)
        return out, IntegralState(eIx, eIR, self.measure(state.accel, v, out, R, meas))
