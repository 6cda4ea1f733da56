"""Geometric tracking control on SE(3) (Lee, Leok & McClamroch 2010), eqs. f, A, Mc, Rc, C, ex-Psi.

With ``Delta1_bar = Delta2_bar = 0`` this is the plain geometric controller; the adaptive
controller passes its networks' estimates. ``Omega_c`` and ``dOmega_c`` are analytic: the jets
of ``A`` (value and two derivatives) come from ``x_d`` up to the 4th derivative and the
simplified model with ``Delta1_bar`` (eq. E1; its own time derivative is neglected, as the
paper's bound ||dDelta1_bar|| <= delta_2 allows), then ``b3c``, ``C``, ``b2c``, ``b1c`` follow by
the product rules of :mod:`quadnn.jet`.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import Tensor

from quadnn import jet
from quadnn.so3 import vee


@dataclass
class ControlOutput:
    """Everything one control evaluation produces; shapes for batch ``*b``."""

    f: Tensor  # (*b,) N, total thrust, eq. f
    M: Tensor  # (*b, 3) N m, eq. Mc
    ex: Tensor  # (*b, 3) m, eq. ex
    ev: Tensor  # (*b, 3) m/s, eq. ev
    eR: Tensor  # (*b, 3), eq. eR
    eOmega: Tensor  # (*b, 3) rad/s, eq. eomega
    Psi: Tensor  # (*b,), eq. Psi
    Rc: Tensor  # (*b, 3, 3)
    Omega_c: Tensor  # (*b, 3) rad/s
    dOmega_c: Tensor  # (*b, 3) rad/s^2
    Delta1_bar: Tensor  # (*b, 3) N
    Delta2_bar: Tensor  # (*b, 3) N m


def geometric_control(
    x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, xd: Tensor, b1d: Tensor,
    m: float, J: Tensor, g: float, kx: float, kv: float, kR: float, kOmega: float,
    Delta1_bar: Tensor, Delta2_bar: Tensor,
) -> ControlOutput:  # fmt: skip
    """One evaluation of eqs. f, A, Mc.

    x, v, Omega: (*b, 3); R: (*b, 3, 3); xd: (*b, 5, 3) desired position and 4 derivatives;
    b1d: (*b, 3, 3) heading and 2 derivatives; J: (3, 3); Delta*_bar: (*b, 3).
    """
    e3 = torch.tensor([0.0, 0.0, 1.0], dtype=x.dtype)
    ex = x - xd[..., 0, :]  # eq. ex
    ev = v - xd[..., 1, :]  # eq. ev
    A = Delta1_bar - kx * ex - kv * ev + m * (xd[..., 2, :] - g * e3)  # eq. A
    Re3 = R[..., :, 2]
    f = -(A * Re3).sum(-1)  # eq. f

    # jets of A from the simplified model m dv = m g e3 - f R e3 - Delta1_bar (eq. E1)
    dev = g * e3 - (f[..., None] * Re3 + Delta1_bar) / m - xd[..., 2, :]
    dA = -kx * ev - kv * dev + m * xd[..., 3, :]
    RWe3 = R @ torch.stack([Omega[..., 1], -Omega[..., 0], torch.zeros_like(Omega[..., 0])], -1)[..., None]
    RWe3 = RWe3[..., 0]  # d(R e3)/dt = R hat(Omega) e3
    df = -(dA * Re3 + A * RWe3).sum(-1)
    ddev = -(df[..., None] * Re3 + f[..., None] * RWe3) / m - xd[..., 3, :]
    ddA = -kx * dev - kv * ddev + m * xd[..., 4, :]

    b3, _ = jet.normalize(-torch.stack([A, dA, ddA], dim=-2))  # b3c = -A/|A|
    b2, _ = jet.normalize(jet.cross(b3, b1d))  # b2c = (b3c x b1d)/|.|, eq. C
    b1 = jet.cross(b2, b3)  # eq. Rc
    Rcj = torch.stack([b1, b2, b3], dim=-1)  # (*b, 3 orders, 3, 3), columns b1c b2c b3c
    Rc, dRc, ddRc = Rcj.unbind(-3)
    RcT = Rc.transpose(-1, -2)
    Omega_c = vee(RcT @ dRc)  # hat(Omega_c) = Rc^T dRc
    dOmega_c = vee(RcT @ ddRc)  # d/dt(Rc^T dRc) = dRc^T dRc (symmetric) + Rc^T ddRc

    RtRc = R.transpose(-1, -2) @ Rc
    eR = 0.5 * vee(RtRc.transpose(-1, -2) - RtRc)  # eq. eR: (Rc^T R - R^T Rc)^vee / 2
    RtRcWc = (RtRc @ Omega_c[..., None])[..., 0]
    eOmega = Omega - RtRcWc  # eq. eomega
    JW = Omega @ J.T
    inner = torch.linalg.cross(Omega, RtRcWc, dim=-1) - (RtRc @ dOmega_c[..., None])[..., 0]
    M = Delta2_bar - kR * eR - kOmega * eOmega + torch.linalg.cross(Omega, JW, dim=-1) - inner @ J.T  # eq. Mc
    Psi = 0.5 * (3.0 - RtRc.diagonal(dim1=-2, dim2=-1).sum(-1))  # eq. Psi
    return ControlOutput(f, M, ex, ev, eR, eOmega, Psi, Rc, Omega_c, dOmega_c, Delta1_bar, Delta2_bar)


class GeometricController:
    """The plain geometric controller: ``Delta_bar = 0``; stateless."""

    name = "geometric"

    def __init__(self, m: float, J: Tensor, g: float, gains) -> None:
        self.m, self.J, self.g, self.gains = m, J, g, gains

    def reset(self, seeds: list[int] | None = None) -> None:
        """No internal state."""

    def __call__(self, x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, xd: Tensor, b1d: Tensor,
                 Delta1_bar: Tensor | None = None, Delta2_bar: Tensor | None = None) -> ControlOutput:
        z = torch.zeros_like(x)
        g = self.gains
        return geometric_control(x, v, R, Omega, xd, b1d, self.m, self.J, self.g, g.kx, g.kv, g.kR, g.kOmega,
                                 z if Delta1_bar is None else Delta1_bar, z if Delta2_bar is None else Delta2_bar)

    def advance(self, dt: float) -> None:
        """No internal state."""

    def weight_norms(self) -> dict[str, Tensor]:
        return {}
