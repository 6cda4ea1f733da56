"""Thrust allocation: total thrust and moment to rotor speeds (eqs. E3, E4 and the matrix after eqn:Psi).

The matrix is built from the rotor geometry ``r_j`` and ``C_TQ`` rather than typed: the printed
second row ``[0 -dh 0 -dh]`` is singular (docs/model.md section 3).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import torch
from torch import Tensor

from quadnn.so3 import matmul

E3 = (0.0, 0.0, 1.0)


def rotor_positions(d_h: float, d_v: float) -> Tensor:
    """``r_j`` in the body frame, ``(4, 3)`` m (docs/model.md section 1)."""
    return torch.tensor([[d_h, 0, d_v], [0, -d_h, d_v], [-d_h, 0, d_v], [0, d_h, d_v]], dtype=torch.float64)


def allocation_matrix(r: Tensor, C_TQ: float) -> Tensor:
    """``[f, M] = B T'`` for the simplified model, ``(4, 4)``.

    Column j: ``[1, -(r_j x e3), -(-1)^(j+1) C_TQ e3 . e3]`` from eq. E4.
    """
    e3 = torch.tensor(E3, dtype=r.dtype)
    arm = -torch.linalg.cross(r, e3.expand_as(r), dim=-1)  # (4, 3), moment per unit thrust
    sgn = torch.tensor([1.0, -1.0, 1.0, -1.0], dtype=r.dtype)  # (-1)^(j+1)
    arm[:, 2] = arm[:, 2] - sgn * C_TQ
    return torch.cat([torch.ones(1, 4, dtype=r.dtype), arm.T], dim=0)


class AllocationParams(NamedTuple):
    """What :func:`allocate` reads, as tensors."""

    C_T_prime: Tensor  # N s^2, thrust constant of the simplified model
    omega_min: Tensor  # rad/s, motor limits
    omega_max: Tensor
    B_inv_T: Tensor  # (4, 4), transpose of the inverse allocation matrix
    B: Tensor  # (4, 4), the allocation matrix: [f, M] = B T'


ALLOCATIONS = ("desaturate", "clip")

#: an allocation: ``(f (B,) N, M (B, 3) N m, p) -> (omega (B, 4) rad/s, saturated (B,), yaw_lost (B,),
#: authority (B,))``, as :func:`allocate` and :func:`allocate_desaturating`
Allocate = Callable[[Tensor, Tensor, AllocationParams], tuple[Tensor, Tensor, Tensor, Tensor]]


def allocate(f: Tensor, M: Tensor, p: AllocationParams) -> tuple[Tensor, Tensor, Tensor, Tensor]:
    """Per-rotor clip: ``omega = sqrt(clip(T', 0) / C'_T)`` limited to the motor range.

    ``(*b,), (*b, 3) -> omega (*b, 4), saturated (*b,) bool, yaw given up (*b,) N m, authority (*b,)``.
    ``T' = B^-1 [f, M]``; ``saturated`` when a speed was clipped or a rotor would need to push.
    Each rotor is clipped on its own, so a large yaw demand also costs thrust and roll/pitch
    moment. ``authority`` in [0, 1], continuous: 1 minus the largest rotor's thrust shortfall
    relative to the largest thrust (the share of the command delivered; 1 when nothing clips).
    """
    T = matmul(torch.cat([f[..., None], M], dim=-1).unsqueeze(-2), p.B_inv_T).squeeze(-2)
    omega = (T.clamp_min(0.0) / p.C_T_prime).sqrt()
    clipped = omega.clamp(p.omega_min, p.omega_max)
    saturated = ((clipped != omega) | (T < 0)).any(-1)
    T_del = p.C_T_prime * clipped * clipped
    authority = (1 - (T_del - T).abs().amax(-1) / (p.C_T_prime * p.omega_max**2)).clamp(0.0, 1.0)
    return clipped, saturated, M[..., 2] - _yaw_of(T_del, p), authority


def _yaw_of(T: Tensor, p: AllocationParams) -> Tensor:
    """The yaw moment ``(B T')_4`` of rotor thrusts ``T (*b, 4)``."""
    return (T * p.B[3]).sum(-1)


def _scale_into(base: Tensor, step: Tensor, T_min: Tensor, T_max: Tensor) -> Tensor:
    """The largest ``a`` in [0, 1] with ``T_min <= base + a step <= T_max`` for every rotor, ``(*b,)``
    (``base`` inside the limits; branch-free)."""
    big = torch.full_like(step, 2.0)
    up = torch.where(step > 0, (T_max - base) / step.clamp_min(1e-300), big)
    down = torch.where(step < 0, (T_min - base) / step.clamp_max(-1e-300), big)
    return torch.minimum(up, down).amin(-1).clamp(0.0, 1.0)


def allocate_desaturating(f: Tensor, M: Tensor, p: AllocationParams) -> tuple[Tensor, Tensor, Tensor, Tensor]:
    """Allocation that gives up yaw first, then thrust, then roll/pitch (as flight stacks do).

    The rotor thrusts are ``T' = T_f + r T_rp + delta 1 + s T_yaw`` (``T_f = B^-1 [f, 0, 0, 0]``,
    ``T_rp``, ``T_yaw`` the parts of the roll/pitch and yaw moments; ``1`` the same change of every
    rotor, i.e. of the collective thrust, which moves no moment for this geometry): the roll/pitch
    moment is kept whole when it fits in the motor range, ``r < 1`` only when it alone does not;
    the collective then moves by the least ``delta`` that brings every rotor inside
    ``[C'_T omega_min^2, C'_T omega_max^2]`` (thrust is given up before attitude: with thrust
    first, a saturated vehicle loses its attitude and flips); then the largest ``s`` in [0, 1]
    that keeps the rotors inside. ``saturated`` when ``r`` or ``s`` < 1 or the thrust moved;
    ``authority = r f_delivered / f`` (thrust and roll/pitch, the axes the networks' errors live
    on; the yaw given up is its own output), continuous in ``f, M``.
    """
    Bt = p.B_inv_T  # rows: the rotor thrusts per unit f, M_1, M_2, M_3
    T_min, T_max = p.C_T_prime * p.omega_min**2, p.C_T_prime * p.omega_max**2
    Tf_raw = f[..., None] * Bt[0]
    T_rp = M[..., 0, None] * Bt[1] + M[..., 1, None] * Bt[2]
    span = T_rp.amax(-1) - T_rp.amin(-1)
    r = ((T_max - T_min) / span.clamp_min(1e-300)).clamp(max=1.0)  # roll/pitch alone must fit
    rp = r[..., None] * T_rp
    # the least collective change that fits every rotor: Tf + rp + delta in [T_min, T_max]
    lo = (T_min - (Tf_raw + rp)).amax(-1)  # delta >= lo
    hi = (T_max - (Tf_raw + rp)).amin(-1)  # delta <= hi (lo <= hi once r fits the span)
    delta = torch.maximum(torch.minimum(torch.zeros_like(lo), hi), lo)
    base = Tf_raw + rp + delta[..., None]
    T_yaw = M[..., 2, None] * Bt[3]
    s = _scale_into(base, T_yaw, T_min, T_max)
    T_raw = base + s[..., None] * T_yaw
    T = T_raw.clamp(T_min, T_max)  # round-off only: the scaling kept every rotor inside
    saturated = (r < 1) | (s < 1) | (delta != 0) | (T != T_raw).any(-1)
    f_delivered = f + delta * Bt.shape[-1]  # every rotor moved by delta
    authority = r * f_delivered / f.clamp_min(1e-300)
    return (T / p.C_T_prime).sqrt(), saturated, (1 - s) * M[..., 2], authority.clamp(0.0, 1.0)


class Allocator:
    """Rotor speeds for ``f`` (N) and ``M`` (N m) with the geometry's matrix; ``mode`` is ``desaturate``
    (:func:`allocate_desaturating`, default) or ``clip`` (:func:`allocate`)."""

    def __init__(
        self, r: Tensor, C_T_prime: float, C_TQ: float, omega_min: float, omega_max: float, mode: str = "desaturate"
    ) -> None:
        if mode not in ALLOCATIONS:
            raise ValueError(f"allocation mode {mode!r}: allowed {list(ALLOCATIONS)}")
        self.mode = mode
        self.fn = allocate_desaturating if mode == "desaturate" else allocate
        self.B = allocation_matrix(r, C_TQ)
        self.B_inv_T = torch.linalg.inv(self.B).T.contiguous()
        self.C_T_prime = C_T_prime
        self.omega_min, self.omega_max = omega_min, omega_max

    def parameters(self) -> AllocationParams:
        """What :func:`allocate` reads, by name."""

        def t(v: float) -> Tensor:
            return torch.tensor(float(v), dtype=torch.float64)

        return AllocationParams(t(self.C_T_prime), t(self.omega_min), t(self.omega_max), self.B_inv_T, self.B)

    def __call__(self, f: Tensor, M: Tensor) -> tuple[Tensor, Tensor, Tensor, Tensor]:
        """``(*b,), (*b, 3) -> omega (*b, 4) rad/s, saturated (*b,) bool, yaw given up (*b,) N m,
        authority (*b,)`` in [0, 1]."""
        return self.fn(f, M, self.parameters())
