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
from quadnn.jit import script
from quadnn.so3 import matmul, matvec, vee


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
    out = _core()(x, v, R, Omega, xd, b1d, m, J, g, kx, kv, kR, kOmega, Delta1_bar, Delta2_bar)
    return ControlOutput(*out, Delta1_bar, Delta2_bar)


_CORE = None


def _core():
    """The TorchScript-compiled :func:`_geometric_core` (same results, about half the dispatch cost
    per step on the CPU; benchmarks/closed_loop.py). ``QUADNN_NO_SCRIPT=1`` runs it eagerly."""
    global _CORE
    if _CORE is None:
        _CORE = script(_geometric_core)
    return _CORE


def _geometric_core(
    x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, xd: Tensor, b1d: Tensor,
    m: float, J: Tensor, g: float, kx: float, kv: float, kR: float, kOmega: float,
    Delta1_bar: Tensor, Delta2_bar: Tensor,
) -> tuple[Tensor, Tensor, Tensor, Tensor, Tensor, Tensor, Tensor, Tensor, Tensor, Tensor]:  # fmt: skip
    xd0, xd1, xd2, xd3, xd4 = xd.unbind(-2)
    ex = x - xd0  # eq. ex
    ev = v - xd1  # eq. ev
    A = Delta1_bar - kx * ex - kv * ev + m * xd2  # eq. A, without the gravity term ...
    A[..., 2] -= m * g  # ... - m g e3
    Re3 = R[..., 2]  # third column of R: R e3
    f = -torch.linalg.vecdot(A, Re3)  # eq. f

    # jets of A from the simplified model m dv = m g e3 - f R e3 - Delta1_bar (eq. E1)
    dev = -(f.unsqueeze(-1) * Re3 + Delta1_bar) / m - xd2
    dev[..., 2] += g
    dA = -kx * ev - kv * dev + m * xd3
    W1, W2, _ = Omega.unbind(-1)
    RWe3 = matvec(R, torch.stack([W2, -W1, torch.zeros_like(W1)], -1))  # d(R e3)/dt = R (Omega x e3)
    df = -(torch.linalg.vecdot(dA, Re3) + torch.linalg.vecdot(A, RWe3))
    ddev = -(df.unsqueeze(-1) * Re3 + f.unsqueeze(-1) * RWe3) / m - xd3
    ddA = -kx * dev - kv * ddev + m * xd4

    b3, _ = jet.normalize(-torch.stack([A, dA, ddA], dim=-2))  # b3c = -A/|A|
    b2, _ = jet.normalize(jet.cross(b3, b1d))  # b2c = (b3c x b1d)/|.|, eq. C
    b1 = jet.cross(b2, b3)  # eq. Rc
    # hat(Omega_c) = Rc^T dRc, so Omega_c = (b3.b2', b1.b3', b2.b1'); differentiate once more
    # for dOmega_c: d/dt of the same dot products
    (b10, b11, b12), (b20, b21, b22), (b30, b31, b32) = b1.unbind(-2), b2.unbind(-2), b3.unbind(-2)
    lhs0 = torch.stack([b30, b10, b20], dim=-2)
    lhs1 = torch.stack([b31, b11, b21], dim=-2)
    rhs1 = torch.stack([b21, b31, b11], dim=-2)
    rhs2 = torch.stack([b22, b32, b12], dim=-2)
    Omega_c = (lhs0 * rhs1).sum(-1)
    dOmega_c = (lhs1 * rhs1 + lhs0 * rhs2).sum(-1)
    Rc = torch.stack([b10, b20, b30], dim=-1)

    RtRc = matmul(R.transpose(-1, -2), Rc)
    eR = 0.5 * vee(RtRc.transpose(-1, -2) - RtRc)  # eq. eR: (Rc^T R - R^T Rc)^vee / 2
    RtRcWc = matvec(RtRc, Omega_c)
    eOmega = Omega - RtRcWc  # eq. eomega
    JW = Omega @ J.T
    inner = torch.linalg.cross(Omega, RtRcWc, dim=-1) - matvec(RtRc, dOmega_c)
    M = Delta2_bar - kR * eR - kOmega * eOmega + torch.linalg.cross(Omega, JW, dim=-1) - inner @ J.T  # eq. Mc
    Psi = 0.5 * (3.0 - RtRc.diagonal(dim1=-2, dim2=-1).sum(-1))  # eq. Psi
    return f, M, ex, ev, eR, eOmega, Psi, Rc, Omega_c, dOmega_c


class GeometricController:
    """The plain geometric controller: ``Delta_bar = 0``; stateless."""

    name = "geometric"

    def __init__(self, m: float, J: Tensor, g: float, gains) -> None:
        self.m, self.J, self.g, self.gains = m, J, g, gains

    def reset(self, seeds: list[int] | None = None) -> None:
        """No internal state."""

    def __call__(
        self,
        x: Tensor,
        v: Tensor,
        R: Tensor,
        Omega: Tensor,
        xd: Tensor,
        b1d: Tensor,
        Delta1_bar: Tensor | None = None,
        Delta2_bar: Tensor | None = None,
    ) -> ControlOutput:
        z = torch.zeros_like(x)
        g = self.gains
        return geometric_control(
            x,
            v,
            R,
            Omega,
            xd,
            b1d,
            self.m,
            self.J,
            self.g,
            g.kx,
            g.kv,
            g.kR,
            g.kOmega,
            z if Delta1_bar is None else Delta1_bar,
            z if Delta2_bar is None else Delta2_bar,
        )

    def advance(self, dt: float) -> None:
        """No internal state."""

    def weight_norms(self) -> dict[str, Tensor]:
        return {}
