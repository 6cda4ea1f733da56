"""L1 adaptive augmentation of the geometric controller (Wu, Cheng, Zhao et al., "L1Quad", 2023).

Three parts, on the translational (``v``, inertial frame) and rotational (``Omega``, body
frame) dynamics of the controller's model (eqs. E1, E2, docs/model.md section 6):

- **State predictor** (``z_hat = [v_hat, Omega_hat]``, ``z_tilde = z_hat - z``)::

      dv_hat/dt     = g e3 - f R e3 / m - sigma_f / m - a_v z_tilde_v
      dOmega_hat/dt = J^-1 (M - Omega x J Omega - sigma_M) - a_Omega z_tilde_Omega

  with the commanded ``f, M`` of the period (a rotor-limited period shows up as uncertainty).
- **Piecewise-constant adaptation** every ``Ts``: with ``A_s = -a I``,
  ``Phi(Ts) = A_s^-1 (e^{A_s Ts} - I)``, the law ``sigma_hat = -Phi^-1 e^{A_s Ts} z_tilde`` reads,
  in this sign convention (the disturbance is subtracted, as ``Delta_i`` in eqs. E1, E2),
  ``sigma_f = m a e^{-a Ts} / (1 - e^{-a Ts}) z_tilde_v`` and likewise ``sigma_M`` with ``J``.
- **Low-pass filter** ``C(s) = w / (s + w)`` on each channel (exact discretisation over the
  control period): the filtered ``sigma_f, sigma_M`` enter eqs. A and Mc as ``Delta1_bar`` and
  ``Delta2_bar``, and the filter's output rate ``w (sigma_f - y_f)`` as ``dDelta1_bar/dt``.

Choices written down: L1Quad compensates only the matched uncertainty (the thrust-axis force and
the moments); the geometric controller's outer loop takes a 3-D force ``A``, so here the whole
``sigma_f`` is compensated through ``A`` by default (``compensate: full``); ``compensate:
matched`` keeps only its ``b3`` component, as in L1Quad. ``Ts: 0`` means one control period.
The predictor starts at the measured state on the first period (no initial transient).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import torch
from torch import Tensor

from quadnn.controllers.geometric import AccelState, GeometricController, GeometricParams, geometric_control
from quadnn.controllers.protocol import ControlOutput
from quadnn.params import GeometricGains
from quadnn.ranges import ConfigError, check_fields, num

COMPENSATE = ("full", "matched")


@dataclass(frozen=True)
class L1Options:
    """``controller.options`` of ``l1``; defaults chosen in docs/choices.md ("Baselines' defaults")."""

    a_v: float = num(5.0, gt=0)  # 1/s, predictor pole of the translational channel (A_s = -a_v I)
    a_Omega: float = num(5.0, gt=0)  # 1/s, predictor pole of the rotational channel
    Ts: float = num(0.0, ge=0)  # s, adaptation sample time, a multiple of the control period (0: one period)
    bandwidth_force: float = num(10.0, gt=0)  # rad/s, C(s) of sigma_f
    bandwidth_moment: float = num(10.0, gt=0)  # rad/s, C(s) of sigma_M
    compensate: str = "full"  # full | matched (the b3 component of sigma_f only, as L1Quad)

    def validate(self, prefix: str) -> None:
        check_fields(self, prefix)
        if self.compensate not in COMPENSATE:
            raise ConfigError(f"{prefix}.compensate = {self.compensate!r}: allowed {list(COMPENSATE)}")

    def check_rate(self, rate: float, prefix: str) -> None:
        """``Ts`` must be a whole number of control periods ``1/rate``."""
        n = self.Ts * rate
        if self.Ts and (n < 1 - 1e-9 or abs(n - round(n)) > 1e-6 * max(n, 1)):
            raise ConfigError(
                f"{prefix}.Ts = {self.Ts!r}: must be 0 (one control period) or a whole multiple of the "
                f"control period 1/sim.rate = {1 / rate:g} s"
            )


class L1Params(NamedTuple):
    geometric: GeometricParams
    gain_v: Tensor  # 1/s, a e^{-a Ts} / (1 - e^{-a Ts}) of the translational channel
    gain_Omega: Tensor  # 1/s
    a_v: Tensor
    a_Omega: Tensor
    w_f: Tensor  # rad/s, filter bandwidths
    w_M: Tensor
    alpha_f: Tensor  # 1 - e^{-w dt}: the exact discrete filter step
    alpha_M: Tensor
    hold: Tensor  # Ts in control periods (an integer, as a float)
    dt: Tensor  # s


class L1State(NamedTuple):
    v_hat: Tensor  # (B, 3) m/s
    Omega_hat: Tensor  # (B, 3) rad/s
    sigma_f: Tensor  # (B, 3) N, the adapted (held) estimate
    sigma_M: Tensor  # (B, 3) N m
    y_f: Tensor  # (B, 3) N, filtered: Delta1_bar
    y_M: Tensor  # (B, 3) N m, filtered: Delta2_bar
    k: Tensor  # (B,) periods flown
    accel: AccelState  # the measured acceleration's state (GeometricController.acceleration_state)


def _gain(a: float, Ts: float) -> float:
    """``Phi(Ts)^-1 e^{A_s Ts}`` for ``A_s = -a``: ``a e^{-a Ts} / (1 - e^{-a Ts})``."""
    return a * math.exp(-a * Ts) / -math.expm1(-a * Ts)


class L1Controller(GeometricController):
    """``l1``: the geometric controller plus the L1 predictor, adaptation and filter above."""

    name = "l1"

    def __init__(
        self,
        m: float,
        J: Sequence[float],
        g: float,
        gains: GeometricGains | None,
        options: L1Options,
        acceleration: str = "measured",
    ) -> None:
        super().__init__(m, J, g, gains, acceleration)
        self.options = options

    def structure(self) -> tuple:
        return (self.name, self.acceleration, self.options.compensate)

    def parameters(self, dt: float) -> L1Params:
        o = self.options
        hold = max(round(o.Ts / dt), 1) if o.Ts else 1
        Ts = hold * dt
        t = lambda v: torch.tensor(float(v), dtype=torch.float64)  # noqa: E731
        return L1Params(
            self.geometric_parameters(dt), t(_gain(o.a_v, Ts)), t(_gain(o.a_Omega, Ts)), t(o.a_v), t(o.a_Omega),
            t(o.bandwidth_force), t(o.bandwidth_moment), t(-math.expm1(-o.bandwidth_force * dt)),
            t(-math.expm1(-o.bandwidth_moment * dt)), t(hold), t(dt),
        )  # fmt: skip

    def initial_state(self, seeds: Sequence[int]) -> L1State:
        z = lambda: torch.zeros(len(seeds), 3, dtype=torch.float64)  # noqa: E731
        k = torch.zeros(len(seeds), dtype=torch.float64)
        return L1State(z(), z(), z(), z(), z(), z(), k, self.acceleration_state(len(seeds)))

    def law(
        self, x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, xd: Tensor, b1d: Tensor, state: L1State, p: L1Params
    ) -> tuple[ControlOutput, L1State]:
        gp, s = p.geometric, state
        first = (s.k == 0).unsqueeze(-1)
        v_hat = torch.where(first, v, s.v_hat)  # the predictor starts at the measured state
        Om_hat = torch.where(first, Omega, s.Omega_hat)
        vt, Wt = v_hat - v, Om_hat - Omega
        sample = (torch.remainder(s.k, p.hold) == 0).unsqueeze(-1)  # piecewise-constant adaptation
        sigma_f = torch.where(sample, gp.m * p.gain_v * vt, s.sigma_f)
        sigma_M = torch.where(sample, gp.J * p.gain_Omega * Wt, s.sigma_M)
        y_f = s.y_f + p.alpha_f * (sigma_f - s.y_f)  # C(s), one period
        y_M = s.y_M + p.alpha_M * (sigma_M - s.y_M)
        D1, dD1 = y_f, p.w_f * (sigma_f - y_f)
        if self.options.compensate == "matched":  # structure, not a tensor branch: the b3 component only
            # (its rate neglects the turning of b3)
            b3 = R[..., 2]
            D1, dD1 = (D1 * b3).sum(-1, keepdim=True) * b3, (dD1 * b3).sum(-1, keepdim=True) * b3
        meas = self.measured(s.accel, v, R, gp, D1)
        out = geometric_control(x, v, R, Omega, xd, b1d, gp, D1, y_M, lambda dv: dD1, meas)
        dv_hat = -(out.f.unsqueeze(-1) * R[..., 2] + sigma_f) / gp.m - p.a_v * vt
        dv_hat[..., 2] += gp.g
        JW = gp.J * Omega
        dW_hat = (out.M - torch.linalg.cross(Omega, JW, dim=-1) - sigma_M) / gp.J - p.a_Omega * Wt
        nxt_accel = self.measure(s.accel, v, out, R, meas)
        nxt = L1State(v_hat + p.dt * dv_hat, Om_hat + p.dt * dW_hat, sigma_f, sigma_M, y_f, y_M, s.k + 1, nxt_accel)
        return out, nxt
