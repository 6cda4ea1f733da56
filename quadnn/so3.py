"""SO(3) maths on batched tensors: ``(*b, 3)`` vectors, ``(*b, 3, 3)`` matrices.

Names follow ``source_to_target``. One code path serves a single vehicle (batch shape ``()``)
and many.
"""

from __future__ import annotations

import torch
from torch import Tensor

_EPS_SMALL_ANGLE = 1e-4  # rad: below this the series of sin/cos terms are exact to round-off


def hat(w: Tensor) -> Tensor:
    """``(*b, 3) -> (*b, 3, 3)`` with ``hat(w) @ y == cross(w, y)``."""
    z = torch.zeros_like(w[..., 0])
    w1, w2, w3 = w.unbind(-1)
    return torch.stack([z, -w3, w2, w3, z, -w1, -w2, w1, z], dim=-1).unflatten(-1, (3, 3))


def vee(S: Tensor) -> Tensor:
    """Inverse of :func:`hat`, ``(*b, 3, 3) -> (*b, 3)``; uses the skew part of ``S``."""
    return 0.5 * torch.stack(
        [S[..., 2, 1] - S[..., 1, 2], S[..., 0, 2] - S[..., 2, 0], S[..., 1, 0] - S[..., 0, 1]], dim=-1
    )


def rotvec_to_rotmat(w: Tensor) -> Tensor:
    """Exponential map ``exp(hat(w))`` by Rodrigues' formula, ``(*b, 3) -> (*b, 3, 3)``."""
    t2 = (w * w).sum(-1)
    t = t2.sqrt()
    small = t < _EPS_SMALL_ANGLE
    ts = torch.where(small, torch.ones_like(t), t)
    a = torch.where(small, 1 - t2 / 6, torch.sin(ts) / ts)
    b = torch.where(small, 0.5 - t2 / 24, (1 - torch.cos(ts)) / (ts * ts))
    K = hat(w)
    eye = torch.eye(3, dtype=w.dtype, device=w.device).expand(K.shape)
    return eye + a[..., None, None] * K + b[..., None, None] * matmul(K, K)  # (no GEMM: see matmul)


def rotmat_to_rotvec(R: Tensor) -> Tensor:
    """Logarithm map, ``(*b, 3, 3) -> (*b, 3)`` with angle in ``[0, pi]``."""
    cos = ((R.diagonal(dim1=-2, dim2=-1).sum(-1) - 1) / 2).clamp(-1.0, 1.0)
    angle = torch.acos(cos)
    axis_unnorm = 2 * vee(R)  # = 2 sin(angle) * axis
    sin = torch.sin(angle)
    small = angle < _EPS_SMALL_ANGLE
    near_pi = angle > torch.pi - 1e-3
    scale = torch.where(small, 0.5 + angle**2 / 12, angle / (2 * torch.where(small, torch.ones_like(sin), sin)))
    w = scale[..., None] * axis_unnorm
    # near pi, sin -> 0: take the axis from the symmetric part, R + I = 2 a a^T (1 - cos) + ...
    B = (R + R.transpose(-1, -2)) / 2 - cos[..., None, None] * torch.eye(3, dtype=R.dtype)
    k = B.diagonal(dim1=-2, dim2=-1).argmax(-1)
    col = torch.gather(B, -1, k[..., None, None].expand(*B.shape[:-1], 1)).squeeze(-1)
    axis_pi = col / col.norm(dim=-1, keepdim=True).clamp_min(1e-300)
    sign = torch.sign((axis_pi * axis_unnorm).sum(-1, keepdim=True))
    axis_pi = axis_pi * torch.where(sign == 0, torch.ones_like(sign), sign)
    return torch.where(near_pi[..., None], angle[..., None] * axis_pi, w)


def rotmat_to_euler(R: Tensor) -> Tensor:
    """Roll, pitch, yaw ``(phi, theta, psi)`` of ``R = Rz(psi) Ry(theta) Rx(phi)`` (3-2-1), ``(*b, 3)``.

    The paper's NN input ``E(R)``; singular at pitch = +-pi/2, where the rotation-matrix feature
    of :mod:`quadnn.nn.features` is the alternative.
    """
    phi = torch.atan2(R[..., 2, 1], R[..., 2, 2])
    theta = torch.asin((-R[..., 2, 0]).clamp(-1.0, 1.0))
    psi = torch.atan2(R[..., 1, 0], R[..., 0, 0])
    return torch.stack([phi, theta, psi], dim=-1)


def euler_to_rotmat(e: Tensor) -> Tensor:
    """Inverse of :func:`rotmat_to_euler`, ``(*b, 3) -> (*b, 3, 3)``."""
    c, s = torch.cos(e), torch.sin(e)
    cf, ct, cp = c.unbind(-1)
    sf, st, sp = s.unbind(-1)
    return torch.stack(
        [
            cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,
            sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,
            -st, ct * sf, ct * cf,
        ],
        dim=-1,
    ).unflatten(-1, (3, 3))  # fmt: skip


def matmul(a: Tensor, b: Tensor) -> Tensor:
    """``a @ b`` for ``(*b, n, k) @ (*b, k, m)``, as a broadcast product and a sum over ``k``.

    The blocks here are small (3x3 rotations and jets, 4x4 allocation, the networks' 7x10 and
    11x3): a batched GEMM of a thousand such blocks costs ~100 us on the CPU against ~10 us for
    the two elementwise kernels, and the compiled backend fuses those into its own loops
    (benchmarks/closed_loop.py). In a one-vehicle artifact a GEMM is also an extern kernel, which
    turns off its stack allocation (quadnn.compiled.aot.STATIC_CONFIGS): two 2 x 2 products as GEMMs
    made the complementary filter's period ~220 us a call against ~30 without (2026-12-24). No
    control period calls ``@`` (tests/test_sensing.py checks). Same result as ``a @ b`` up to summation order.
    """
    return (a.unsqueeze(-1) * b.unsqueeze(-3)).sum(-2)


def matvec(A: Tensor, x: Tensor) -> Tensor:
    """``A x`` for ``(*b, n, k), (*b, k) -> (*b, n)``."""
    return (A * x.unsqueeze(-2)).sum(-1)
