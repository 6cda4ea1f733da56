"""Thrust allocation: total thrust and moment to rotor speeds (eqs. E3, E4 and the matrix after eqn:Psi).

The matrix is built from the rotor geometry ``r_j`` and ``C_TQ`` rather than typed: the printed
second row ``[0 -dh 0 -dh]`` is singular (shared/DESIGN.md section 3).
"""

from __future__ import annotations

from typing import NamedTuple

import torch
from torch import Tensor

from quadnn.so3 import matmul

E3 = (0.0, 0.0, 1.0)


def rotor_positions(d_h: float, d_v: float) -> Tensor:
    """``r_j`` in the body frame, ``(4, 3)`` m (shared/DESIGN.md section 1)."""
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


def allocate(f: Tensor, M: Tensor, p: AllocationParams) -> tuple[Tensor, Tensor]:
    """Rotor speeds ``omega = sqrt(clip(T', 0) / C'_T)``, saturated: ``(*b,), (*b, 3) -> (*b, 4), (*b,) bool``.

    ``T' = B^-1 [f, M]``; ``saturated`` when a speed was clipped or a rotor would need to push.
    """
    T = matmul(torch.cat([f[..., None], M], dim=-1).unsqueeze(-2), p.B_inv_T).squeeze(-2)
    omega = (T.clamp_min(0.0) / p.C_T_prime).sqrt()
    clipped = omega.clamp(p.omega_min, p.omega_max)
    saturated = ((clipped != omega) | (T < 0)).any(-1)
    return clipped, saturated


class Allocator:
    """Rotor speeds for ``f`` (N) and ``M`` (N m) by :func:`allocate`, with the geometry's matrix."""

    def __init__(self, r: Tensor, C_T_prime: float, C_TQ: float, omega_min: float, omega_max: float) -> None:
        self.B = allocation_matrix(r, C_TQ)
        self.B_inv_T = torch.linalg.inv(self.B).T.contiguous()
        self.C_T_prime = C_T_prime
        self.omega_min, self.omega_max = omega_min, omega_max

    def parameters(self) -> AllocationParams:
        """What :func:`allocate` reads, by name."""

        def t(v: float) -> Tensor:
            return torch.tensor(float(v), dtype=torch.float64)

        return AllocationParams(t(self.C_T_prime), t(self.omega_min), t(self.omega_max), self.B_inv_T)

    def __call__(self, f: Tensor, M: Tensor) -> tuple[Tensor, Tensor]:
        """``(*b,), (*b, 3) -> omega (*b, 4) rad/s, saturated (*b,) bool``."""
        return allocate(f, M, self.parameters())
