"""Second-order jets of vectors: a value and its first two time derivatives, ``(*b, 3, n)``.

Axis ``-2`` is the derivative order (0, 1, 2), axis ``-1`` the component. The product rules
below give the derivatives of cross and dot products and of a normalised vector; the geometric
controller uses them for ``R_c``, ``Omega_c`` and ``dOmega_c`` (Lee, Leok & McClamroch 2010;
FDCL's ``deriv_unit_vector``). Leibniz: ``(f g)'' = f'' g + 2 f' g' + f g''``.
"""

from __future__ import annotations

import torch
from torch import Tensor

from quadnn.so3 import matmul


def cross(a: Tensor, b: Tensor) -> Tensor:
    """Jet of ``a x b``: ``(*b, 3, 3), (*b, 3, 3) -> (*b, 3, 3)``."""
    a0, a1, a2 = a.unbind(-2)
    b0, b1, b2 = b.unbind(-2)
    lhs, rhs = torch.broadcast_tensors(
        torch.stack([a0, a1, a0, a2, a1, a0], dim=-2), torch.stack([b0, b0, b1, b0, b1, b2], dim=-2)
    )
    p = torch.linalg.cross(lhs, rhs, dim=-1)  # (*b, 6, 3)
    return torch.stack(
        [p[..., 0, :], p[..., 1, :] + p[..., 2, :], p[..., 3, :] + 2 * p[..., 4, :] + p[..., 5, :]], dim=-2
    )


def dot(a: Tensor, b: Tensor) -> Tensor:
    """Jet of ``a . b``: ``(*b, 3, n), (*b, 3, n) -> (*b, 3)``."""
    p = matmul(a, b.transpose(-1, -2))  # (*b, 3, 3): a^(i) . b^(j)
    return torch.stack(
        [p[..., 0, 0], p[..., 1, 0] + p[..., 0, 1], p[..., 2, 0] + 2 * p[..., 1, 1] + p[..., 0, 2]], dim=-1
    )


def normalize(a: Tensor) -> tuple[Tensor, Tensor]:
    """Jet of ``a / |a|`` and of ``|a|``: ``(*b, 3, 3) -> ((*b, 3, 3), (*b, 3))``."""
    p = matmul(a, a.transpose(-1, -2))
    r0 = p[..., 0, 0].sqrt()
    r1 = p[..., 1, 0] / r0  # d|a|/dt = (a . a') / |a|
    r2 = (p[..., 1, 1] + p[..., 2, 0] - r1 * r1) / r0  # from (|a|^2)'' = 2 |a|'^2 + 2 |a| |a|''
    a0, a1, a2 = a.unbind(-2)
    inv = (1.0 / r0)[..., None]
    u0 = a0 * inv
    u1 = (a1 - u0 * r1[..., None]) * inv
    u2 = (a2 - 2 * u1 * r1[..., None] - u0 * r2[..., None]) * inv
    return torch.stack([u0, u1, u2], dim=-2), torch.stack([r0, r1, r2], dim=-1)
