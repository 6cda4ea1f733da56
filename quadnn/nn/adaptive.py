"""The paper's multilayer network with weights adapted online (eqs. OENN, Wdot, Vdot, NNbound).

``Delta_bar = W^T sigma(V^T x_nn)`` with ``sigma(z) = [1, s(z_1) .. s(z_N2)]``. ``W`` and ``V``
are buffers, advanced by the adaptive laws under ``torch.no_grad()``; there is no autograd graph
and no optimiser. Shapes: ``W (*b, N2 + 1, N3)``, ``V (*b, N1 + 1, N2)``.
"""

from __future__ import annotations

from typing import NamedTuple

import torch
from torch import Tensor, nn

from quadnn.nn.activations import Activation, make_activation
from quadnn.so3 import matmul


class Hidden(NamedTuple):
    """Hidden-layer values kept from the forward pass for the update laws."""

    z: Tensor  # (*b, N2), z_bar = V_bar^T x_nn
    s: Tensor  # (*b, N2), s(z_bar)
    ds: Tensor  # (*b, N2), s'(z_bar): sigma'(z_bar) = [0; diag(ds)]


def project(Z: Tensor, dZ: Tensor, Z_max: float | Tensor) -> Tensor:
    """Gradient projection onto ``||Z||_F <= Z_max`` (Ioannou & Sun, Sec. 4.11.3).

    On or outside the boundary with the rate pointing outward, the outward normal component
    of the rate is removed; elsewhere the rate is returned unchanged (``coef = 0`` exactly).
    Branch-free, so it traces into one compiled graph. ``Z, dZ: (*b, r, c)``.
    """
    nz2 = (Z * Z).sum((-1, -2))
    inner = (Z * dZ).sum((-1, -2))
    outward = (nz2 >= Z_max * Z_max * (1 - 1e-12)) & (inner > 0)
    coef = torch.where(outward, inner / nz2.clamp_min(1e-300), torch.zeros_like(inner))
    return dZ - coef.unsqueeze(-1).unsqueeze(-1) * Z


def retract(Z: Tensor, Z_max: float | Tensor) -> Tensor:
    """Scale ``Z`` back onto the ball after an explicit step.

    With a projected (tangent) rate the Euler step leaves the sphere by ``O(dt^2)`` only; this
    removes that second-order drift so the discrete iterate satisfies the bound at every step.
    Inside the ball the factor is ``Z_max / Z_max = 1`` exactly, so ``Z`` is unchanged bit for bit.
    """
    n = (Z * Z).sum((-1, -2)).sqrt()
    return Z * (Z_max / n.clamp_min(Z_max)).unsqueeze(-1).unsqueeze(-1)


def forward(x_nn: Tensor, W: Tensor, V: Tensor, activation: Activation) -> tuple[Tensor, Hidden]:
    """Eq. OENN: ``x_nn (*b, N1 + 1) -> Delta_bar = W^T sigma(V^T x_nn) (*b, N3)`` and the hidden values."""
    z = matmul(x_nn.unsqueeze(-2), V).squeeze(-2)  # z_bar = V^T x_nn
    s, ds = activation(z)
    sigma = torch.cat([torch.ones_like(z[..., :1]), s], dim=-1)  # [1, s(z)]
    return matmul(sigma.unsqueeze(-2), W).squeeze(-2), Hidden(z, s, ds)


def rates(
    x_nn: Tensor, a: Tensor, h: Hidden, W: Tensor, V: Tensor,
    gamma_w: float | Tensor, gamma_v: float | Tensor, kappa: float | Tensor,
    W_max: float | Tensor, V_max: float | Tensor,
) -> tuple[Tensor, Tensor]:  # fmt: skip
    """Projected eqs. Wdot and Vdot with the estimates ``z_bar`` (shared/DESIGN.md section 4).

    ``dW = -gw [sigma(z) - sigma'(z) z] a^T - kappa gw W``,
    ``dV = -gv x_nn [sigma'(z)^T W a]^T - kappa gv V``; ``a (*b, N3)`` is ``a_1`` or ``a_2``.
    Gains are numbers or 0-d tensors (the compiled backend passes tensors).
    """
    lin = torch.cat([torch.ones_like(h.z[..., :1]), h.s - h.ds * h.z], dim=-1)  # sigma - sigma' z
    dW = -gamma_w * (lin.unsqueeze(-1) * a.unsqueeze(-2) + kappa * W)
    back = h.ds * matmul(W[..., 1:, :], a.unsqueeze(-1)).squeeze(-1)  # sigma'^T W a, (*b, N2)
    dV = -gamma_v * (x_nn.unsqueeze(-1) * back.unsqueeze(-2) + kappa * V)
    return project(W, dW, W_max), project(V, dV, V_max)


def euler_step(
    W: Tensor, dW: Tensor, V: Tensor, dV: Tensor, dt: float | Tensor, W_max: float | Tensor, V_max: float | Tensor
) -> tuple[Tensor, Tensor]:
    """Explicit Euler step of both weights, retracted into their bounds."""
    return retract(W + dt * dW, W_max), retract(V + dt * dV, V_max)


class AdaptiveNetwork(nn.Module):
    """One of the paper's two networks (``i = 1`` position, ``i = 2`` attitude).

    Parameters: ``n_in`` = N1 (inputs without the leading 1), ``n_hidden`` = N2, ``n_out`` = N3;
    ``gamma_w, gamma_v, kappa`` the adaptive-law gains; ``W_max, V_max`` the bounds.
    """

    def __init__(
        self,
        n_in: int,
        n_hidden: int,
        n_out: int,
        activation: str | Activation = "sigmoid",
        gamma_w: float = 10.0,
        gamma_v: float = 1.0,
        kappa: float = 0.01,
        W_max: float = 30.0,
        V_max: float = 30.0,
        init_scale: float = 0.1,
    ) -> None:
        super().__init__()
        self.sizes = (n_in, n_hidden, n_out)
        self.activation = make_activation(activation) if isinstance(activation, str) else activation
        self.gamma_w, self.gamma_v, self.kappa = gamma_w, gamma_v, kappa
        self.W_max, self.V_max, self.init_scale = W_max, V_max, init_scale
        self.register_buffer("W", torch.zeros(n_hidden + 1, n_out, dtype=torch.float64))
        self.register_buffer("V", torch.zeros(n_in + 1, n_hidden, dtype=torch.float64))

    @torch.no_grad()
    def reset(self, generators: list[torch.Generator] | None = None) -> None:
        """Zero ``W``; seeded Gaussian ``V`` with std ``init_scale``, retracted into its bound.

        One generator per vehicle gives batch shape ``(len(generators),)``; ``None`` gives ``()``.
        """
        n_in, n_h, n_out = self.sizes
        gens = generators if generators is not None else [None]
        V = torch.stack([torch.randn(n_in + 1, n_h, dtype=torch.float64, generator=g) for g in gens])
        if generators is None:
            V = V[0]
        self.W = torch.zeros(*V.shape[:-2], n_h + 1, n_out, dtype=torch.float64)
        self.V = retract(V * self.init_scale, self.V_max)

    @torch.no_grad()
    def forward(self, x_nn: Tensor) -> tuple[Tensor, Hidden]:
        """``x_nn (*b, N1 + 1) -> Delta_bar (*b, N3)`` and the hidden values (eq. OENN)."""
        return forward(x_nn, self.W, self.V, self.activation)

    @torch.no_grad()
    def rates(self, x_nn: Tensor, a: Tensor, h: Hidden) -> tuple[Tensor, Tensor]:
        """Projected eqs. Wdot, Vdot at the current weights; see :func:`rates`."""
        return rates(x_nn, a, h, self.W, self.V, self.gamma_w, self.gamma_v, self.kappa, self.W_max, self.V_max)

    @torch.no_grad()
    def advance(self, dW: Tensor, dV: Tensor, dt: float) -> None:
        """Explicit Euler step of the weights (the simulation loop owns time)."""
        W, V = euler_step(self.W, dW, self.V, dV, dt, self.W_max, self.V_max)
        self.W.copy_(W)  # in place: re-registering the buffers costs more than the update itself
        self.V.copy_(V)

    def norms(self) -> tuple[Tensor, Tensor]:
        """``(||W||_F, ||V||_F)``, each ``(*b,)``."""
        return torch.linalg.matrix_norm(self.W), torch.linalg.matrix_norm(self.V)
