"""The paper's multilayer network with weights adapted online (eqs. OENN, Wdot, Vdot, NNbound).

``Delta_bar = W^T sigma(V^T x_nn)`` with ``sigma(z) = [1, s(z_1) .. s(z_N2)]``. ``W`` and ``V``
are state, advanced by the adaptive laws (pure functions of tensors, run under no-grad or
inference mode); there is no autograd graph and no optimiser. Shapes: ``W (*b, N2 + 1, N3)``, ``V (*b, N1 + 1, N2)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import torch
from torch import Tensor, nn

from quadnn.nn.activations import Activation, make_activation
from quadnn.nn.approximator import frobenius, register
from quadnn.params import NetworkParams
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


class MLPGains(NamedTuple):
    """The numbers of eqs. Wdot, Vdot and the bounds, as 0-d tensors."""

    gamma_w: Tensor
    gamma_v: Tensor
    kappa: Tensor
    W_max: Tensor
    V_max: Tensor


class MLPState(NamedTuple):
    """The weights, ``W (*b, N2 + 1, N3)`` and ``V (*b, N1 + 1, N2)``."""

    W: Tensor
    V: Tensor


@register("mlp")
class MLP(nn.Module):
    """The paper's network (``i = 1`` position, ``i = 2`` attitude): an :class:`~quadnn.nn.approximator.Approximator`.

    ``n_in`` = N1 (features without the leading 1), ``params.hidden`` = N2, ``n_out`` = N3. A
    torch module with no parameters for autograd: the weights are state, advanced by the
    projected laws (:func:`rates`, :func:`euler_step`) under no-grad.
    """

    Params = NetworkParams

    def __init__(self, params: NetworkParams, n_in: int, n_out: int) -> None:
        super().__init__()
        self.params, self.n_in, self.n_out = params, n_in, n_out
        self.activation = make_activation(params.activation)

    def structure(self) -> tuple:
        return ("mlp", self.n_in, self.params.hidden, self.n_out, self.params.activation)

    def plugins(self) -> tuple:
        return (type(self), type(self.activation))

    def gains(self) -> MLPGains:
        p = self.params
        return MLPGains(
            *(torch.tensor(float(v), dtype=torch.float64) for v in (p.gamma_w, p.gamma_v, p.kappa, p.W_max, p.V_max))
        )

    def initial_state(self, generators: Sequence[torch.Generator]) -> MLPState:
        """Zero ``W``; seeded Gaussian ``V`` with std ``init_scale``, retracted into its bound."""
        n_h = self.params.hidden
        V = torch.stack([torch.randn(self.n_in + 1, n_h, dtype=torch.float64, generator=g) for g in generators])
        W = torch.zeros(len(generators), n_h + 1, self.n_out, dtype=torch.float64)
        return MLPState(W, retract(V * self.params.init_scale, self.params.V_max))

    def forward(self, x_nn: Tensor, state: MLPState) -> tuple[Tensor, Hidden]:
        return forward(x_nn, state.W, state.V, self.activation)

    def rates(self, x_nn: Tensor, a: Tensor, cache: Hidden, state: MLPState, gains: MLPGains) -> MLPState:
        g = gains
        return MLPState(*rates(x_nn, a, cache, state.W, state.V, g.gamma_w, g.gamma_v, g.kappa, g.W_max, g.V_max))

    def estimate_rate(self, x_nn: Tensor, dx_nn: Tensor, cache: Hidden, state: MLPState, rates: MLPState) -> Tensor:
        """``d/dt [W^T sigma(V^T x)] = dW^T sigma + W^T sigma' (dV^T x + V^T dx)`` (shared/DESIGN.md section 3)."""
        sigma = torch.cat([torch.ones_like(cache.s[..., :1]), cache.s], dim=-1)
        dz = (x_nn.unsqueeze(-1) * rates.V).sum(-2) + (dx_nn.unsqueeze(-1) * state.V).sum(-2)  # (*b, N2)
        return (sigma.unsqueeze(-1) * rates.W).sum(-2) + ((cache.ds * dz).unsqueeze(-1) * state.W[..., 1:, :]).sum(-2)

    def step(self, state: MLPState, rates: MLPState, dt: Tensor, gains: MLPGains) -> MLPState:
        return MLPState(*euler_step(state.W, rates.W, state.V, rates.V, dt, gains.W_max, gains.V_max))

    def weight_norms(self, state: MLPState) -> dict[str, Tensor]:
        return {"W": frobenius(state.W), "V": frobenius(state.V)}
