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
    return dZ - projection_coefficient(nz2, inner, Z_max).unsqueeze(-1).unsqueeze(-1) * Z


def projection_coefficient(nz2: Tensor, inner: Tensor, Z_max: float | Tensor) -> Tensor:
    """``<Z, dZ> / ||Z||^2`` where the rate points out of the ball ``||Z|| <= Z_max``, else 0.

    ``nz2 = ||Z||_F^2`` and ``inner = <Z, dZ>``, ``(*b,)``. Written as two nested ``where``s, not
    ``where(a & b, ...)``: Inductor's C++ backend lowers ``&`` of two vector masks through
    lane-by-lane integer conversions, which cost ~20 % of the adaptive control period when the
    coefficient was recomputed for each of the weights.
    """
    zero = torch.zeros_like(inner)
    on_or_out = nz2 >= Z_max * Z_max * (1 - 1e-12)
    return torch.where(on_or_out, torch.where(inner > 0, inner / nz2.clamp_min(1e-300), zero), zero)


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


class RankOneRate(NamedTuple):
    """A weight's projected rate in the form its law gives it, ``dZ = alpha Z + beta u v^T``.

    ``alpha (*b,)``; ``beta``, the law's ``-gamma``, 0-d (the same for every vehicle);
    ``Z (*b, r, c)`` the weight; ``u (*b, r)``, ``v (*b, c)``; kept with ``p = u^T Z v`` and
    ``nz2 = ||Z||_F^2``, so that the Euler step's retraction and the rate of the estimate need no
    pass over an ``(r, c)`` rate matrix (in the compiled period each weight is then read a few
    times per period, not ~15). :meth:`dense` gives the matrix.
    """

    alpha: Tensor
    beta: Tensor
    Z: Tensor
    u: Tensor
    v: Tensor
    p: Tensor
    nz2: Tensor

    def dense(self) -> Tensor:
        """``dZ (*b, r, c)``."""
        return _mat(self.alpha) * self.Z + _mat(self.beta) * outer(self.u, self.v)

    def euler(self, dt: Tensor | float, Z_max: Tensor | float) -> Tensor:
        """``retract(Z + dt dZ, Z_max)``, its norm from ``||Z + dt dZ||^2 = c^2 nz2 + 2 c d p +
        d^2 |u|^2 |v|^2`` (``c = 1 + dt alpha``, ``d = dt beta``), not from a pass over the
        stepped weight. Inside the ball the factor is ``Z_max / Z_max = 1`` exactly, as in :func:`retract`."""
        c, d = 1 + dt * self.alpha, dt * self.beta
        uu, vv = (self.u * self.u).sum(-1), (self.v * self.v).sum(-1)
        n = (c * c * self.nz2 + 2 * c * d * self.p + d * d * uu * vv).clamp_min(0).sqrt()
        f = Z_max / n.clamp_min(Z_max)
        return _mat(f * c) * self.Z + _mat(f * d) * outer(self.u, self.v)


def _mat(t: Tensor) -> Tensor:
    """``(*b,) -> (*b, 1, 1)``."""
    return t.unsqueeze(-1).unsqueeze(-1)


def outer(u: Tensor, v: Tensor) -> Tensor:
    """``u v^T``: ``(*b, r), (*b, c) -> (*b, r, c)``."""
    return u.unsqueeze(-1) * v.unsqueeze(-2)


def rank_one_rate(
    Z: Tensor, u: Tensor, v: Tensor, p: Tensor, gamma: float | Tensor, kappa: float | Tensor, Z_max: float | Tensor
) -> RankOneRate:
    """The projected law ``proj(-gamma (u v^T + kappa Z))`` of one weight ``Z (*b, r, c)``, given
    ``p = u^T Z v (*b,)`` (the caller has it from products it needs anyway).

    ``<Z, -gamma (u v^T + kappa Z)> = -gamma (p + kappa ||Z||^2)``: the projection (:func:`project`)
    from two numbers per vehicle.
    """
    nz2 = (Z * Z).sum((-1, -2))
    coef = projection_coefficient(nz2, -gamma * (p + kappa * nz2), Z_max)
    return RankOneRate(-gamma * kappa - coef, torch.as_tensor(-gamma, dtype=nz2.dtype), Z, u, v, p, nz2)


def rates(
    x_nn: Tensor, a: Tensor, h: Hidden, W: Tensor, V: Tensor,
    gamma_w: float | Tensor, gamma_v: float | Tensor, kappa: float | Tensor,
    W_max: float | Tensor, V_max: float | Tensor,
) -> tuple[RankOneRate, RankOneRate]:  # fmt: skip
    """Projected eqs. Wdot and Vdot with the estimates ``z_bar`` (docs/model.md section 4).

    ``dW = -gw [sigma(z) - sigma'(z) z] a^T - kappa gw W``,
    ``dV = -gv x_nn [sigma'(z)^T W a]^T - kappa gv V``; ``a (*b, N3)`` is ``a_1`` or ``a_2``.
    Each is rank one plus a multiple of its weight (:class:`RankOneRate`); ``W a`` serves both
    ``dV`` and ``<W, dW>``, and ``x_nn^T V back = z_bar^T back`` gives ``<V, dV>``.
    Gains are numbers or 0-d tensors (the compiled backend passes tensors).
    """
    lin = torch.cat([torch.ones_like(h.z[..., :1]), h.s - h.ds * h.z], dim=-1)  # sigma - sigma' z
    Wa = (W * a.unsqueeze(-2)).sum(-1)  # W a, (*b, N2 + 1)
    back = h.ds * Wa[..., 1:]  # sigma'^T W a, (*b, N2)
    dW = rank_one_rate(W, lin, a, (lin * Wa).sum(-1), gamma_w, kappa, W_max)
    dV = rank_one_rate(V, x_nn, back, (h.z * back).sum(-1), gamma_v, kappa, V_max)
    return dW, dV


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


class MLPRates(NamedTuple):
    """The projected rates of ``W`` and ``V`` in their factored form (:class:`RankOneRate`)."""

    W: RankOneRate
    V: RankOneRate

    def as_state(self) -> MLPState:
        """The rates as matrices, a pytree like the state."""
        return MLPState(self.W.dense(), self.V.dense())


@register("mlp")
class MLP(nn.Module):
    """The paper's network (``i = 1`` position, ``i = 2`` attitude): an :class:`~quadnn.nn.approximator.Approximator`.

    ``n_in`` = N1 (features without the leading 1), ``params.hidden`` = N2, ``n_out`` = N3. A
    torch module with no parameters for autograd: the weights are state, advanced by the
    projected laws (:func:`rates`, :meth:`RankOneRate.euler`) under no-grad.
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

    def rates(self, x_nn: Tensor, a: Tensor, cache: Hidden, state: MLPState, gains: MLPGains) -> MLPRates:
        g = gains
        return MLPRates(*rates(x_nn, a, cache, state.W, state.V, g.gamma_w, g.gamma_v, g.kappa, g.W_max, g.V_max))

    def estimate_rate(self, x_nn: Tensor, dx_nn: Tensor, cache: Hidden, state: MLPState, rates: MLPRates) -> Tensor:
        """``d/dt [W^T sigma(V^T x)] = dW^T sigma + W^T sigma' (dV^T x + V^T dx)`` (docs/model.md section 3).

        With ``dV = alpha_V V + beta_V x back^T``: ``dV^T x = alpha_V z_bar + beta_V |x|^2 back``;
        with ``dW = alpha_W W + beta_W lin a^T``: ``dW^T sigma = alpha_W W^T sigma + beta_W (sigma . lin) a``,
        so ``W`` and ``V`` are each read once here.
        """
        rW, rV = rates
        sigma = torch.cat([torch.ones_like(cache.s[..., :1]), cache.s], dim=-1)
        dz = (
            rV.alpha.unsqueeze(-1) * cache.z
            + (rV.beta * (x_nn * x_nn).sum(-1)).unsqueeze(-1) * rV.v
            + (dx_nn.unsqueeze(-1) * state.V).sum(-2)
        )  # (*b, N2)
        coeff = rW.alpha.unsqueeze(-1) * sigma + torch.cat([torch.zeros_like(dz[..., :1]), cache.ds * dz], dim=-1)
        return (coeff.unsqueeze(-1) * state.W).sum(-2) + (rW.beta * (sigma * rW.u).sum(-1)).unsqueeze(-1) * rW.v

    def step(self, state: MLPState, rates: MLPRates, dt: Tensor, gains: MLPGains) -> MLPState:
        return MLPState(rates.W.euler(dt, gains.W_max), rates.V.euler(dt, gains.V_max))

    def weight_norms(self, state: MLPState) -> dict[str, Tensor]:
        return {"W": frobenius(state.W), "V": frobenius(state.V)}
