"""A deep network with every layer's weights adapted online (Patil, Le, Greene & Dixon, IEEE L-CSS 2022).

``Delta_bar = W^T h_L``, ``h_j = [1, s(V_j^T h_{j-1})]`` for ``j = 1..L`` (``h_0 = x_nn``), so
``V_j (*b, n_{j-1} + 1, n_j)`` and ``W (*b, n_L + 1, N3)``. Patil et al. derive, from a Lyapunov
function with one term per layer, update laws of the form ``dV_j = proj(-Gamma_j (d Phi/d V_j)^T a)``:
each layer's weights move along the Jacobian of the network output with respect to that layer,
contracted with the error signal ``a`` (eq. a1a2), evaluated at the current estimates. Here::

    dW   = -gamma_w (h_L a^T + kappa W)
    dV_j = -gamma_v (h_{j-1} delta_j^T + kappa V_j),   delta_j = d(a^T Phi)/d z_j

with ``delta`` propagated from the output to the input by the chain rule, written out by hand
(no autograd: the weights are state; tests/test_networks.py checks these rates against autograd),
plus the sigma-modification ``kappa`` of the paper's laws, and each layer projected on its own ball
``||V_j||_F <= V_max``, ``||W||_F <= W_max`` (Ioannou & Sun). With one hidden layer these are the
paper's laws without the first-order Taylor term ``- sigma' z`` of eq. Wdot.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import torch
from torch import Tensor, nn

from quadnn.nn.activations import make_activation
from quadnn.nn.adaptive import MLPGains, project, retract
from quadnn.nn.approximator import frobenius, register
from quadnn.ranges import check_names, num


@dataclass(frozen=True)
class DeepParams:
    """Config keys of ``architecture: deep`` (``network.position`` / ``network.attitude``)."""

    architecture: str = "deep"
    activation: str = "sigmoid"  # registry name, quadnn.nn.activations (every hidden layer)
    hidden: tuple[int, ...] = num((8, 8), ge=1, le=1024, integer=True, min_length=2)  # widths n_1..n_L, L >= 2
    features: str = "state"  # registry name, quadnn.nn.features
    gamma_w: float = num(4.0, gt=0)  # adaptation gain of the output layer W (the paper network's)
    gamma_v: float = num(0.2, gt=0)  # adaptation gain of every inner layer V_j
    kappa: float = num(0.001, ge=0)  # sigma-modification
    W_max: float = num(14.2, gt=0)  # ||W|| <= W_max: |Delta1_bar| <= W_max sqrt(8 + 1) = m g at (8, 8)
    V_max: float = num(30.0, gt=0)  # ||V_j|| <= V_max, each layer
    c: float = num(1.0, gt=0)  # c1 or c2 of the error signal a_i (eq. a1a2)
    init_scale: float = num(0.1, ge=0, le=10)  # std of the seeded initial V_j; W starts at zero

    def validate(self, prefix: str) -> None:
        check_names(self, prefix)


class DeepState(NamedTuple):
    """``V``: the inner layers ``(V_1 .. V_L)``, ``W`` the output layer."""

    V: tuple[Tensor, ...]
    W: Tensor


class DeepCache(NamedTuple):
    """What the forward pass keeps: each layer's input ``h_{j-1}`` and ``s'(z_j)``, and ``h_L``."""

    inputs: tuple[Tensor, ...]  # h_0 = x_nn, h_1, .., h_{L-1}
    ds: tuple[Tensor, ...]  # s'(z_j), (*b, n_j)
    h: Tensor  # h_L, (*b, n_L + 1)


def _vecmat(h: Tensor, M: Tensor) -> Tensor:
    """``M^T h``: ``h (*b, r)``, ``M (*b, r, c)`` -> ``(*b, c)``."""
    return (h.unsqueeze(-1) * M).sum(-2)


@register("deep")
class Deep(nn.Module):
    """A deep :class:`~quadnn.nn.approximator.Approximator`; depth and widths from ``params.hidden``."""

    Params = DeepParams

    def __init__(self, params: DeepParams, n_in: int, n_out: int) -> None:
        super().__init__()
        self.params, self.n_in, self.n_out = params, n_in, n_out
        self.activation = make_activation(params.activation)
        self.widths = (n_in, *(int(n) for n in params.hidden))

    def structure(self) -> tuple:
        return ("deep", self.widths, self.n_out, self.params.activation)

    def plugins(self) -> tuple:
        return (type(self), type(self.activation))

    def gains(self) -> MLPGains:
        p = self.params
        return MLPGains(
            *(torch.tensor(float(v), dtype=torch.float64) for v in (p.gamma_w, p.gamma_v, p.kappa, p.W_max, p.V_max))
        )

    def initial_state(self, generators: Sequence[torch.Generator]) -> DeepState:
        """Zero ``W``; seeded Gaussian ``V_j`` (std ``init_scale``), layer by layer, retracted into the bound."""
        p = self.params
        V = tuple(
            retract(
                p.init_scale
                * torch.stack([torch.randn(n0 + 1, n1, dtype=torch.float64, generator=g) for g in generators]),
                p.V_max,
            )
            for n0, n1 in zip(self.widths[:-1], self.widths[1:], strict=True)
        )
        W = torch.zeros(len(generators), self.widths[-1] + 1, self.n_out, dtype=torch.float64)
        return DeepState(V, W)

    def forward(self, x_nn: Tensor, state: DeepState) -> tuple[Tensor, DeepCache]:
        h, inputs, ds = x_nn, [], []
        for V in state.V:
            inputs.append(h)
            s, d = self.activation(_vecmat(h, V))
            ds.append(d)
            h = torch.cat([torch.ones_like(s[..., :1]), s], dim=-1)
        return _vecmat(h, state.W), DeepCache(tuple(inputs), tuple(ds), h)

    def rates(self, x_nn: Tensor, a: Tensor, cache: DeepCache, state: DeepState, gains: MLPGains) -> DeepState:
        g = gains
        dW = -g.gamma_w * (cache.h.unsqueeze(-1) * a.unsqueeze(-2) + g.kappa * state.W)
        back = (state.W[..., 1:, :] * a.unsqueeze(-2)).sum(-1)  # d(a^T Phi)/d s_L, (*b, n_L)
        dV: list[Tensor] = []
        for j in reversed(range(len(state.V))):
            delta = back * cache.ds[j]  # d(a^T Phi)/d z_j
            dV.append(-g.gamma_v * (cache.inputs[j].unsqueeze(-1) * delta.unsqueeze(-2) + g.kappa * state.V[j]))
            back = (state.V[j][..., 1:, :] * delta.unsqueeze(-2)).sum(-1)  # to s_{j-1} (row 0 is the bias)
        dV.reverse()
        return DeepState(tuple(project(V, d, g.V_max) for V, d in zip(state.V, dV, strict=True)),
                         project(state.W, dW, g.W_max))  # fmt: skip

    def estimate_rate(
        self, x_nn: Tensor, dx_nn: Tensor, cache: DeepCache, state: DeepState, rates: DeepState
    ) -> Tensor:
        """Forward-mode chain rule: ``dh_j = [0, s'(z_j) (dV_j^T h_{j-1} + V_j^T dh_{j-1})]``, then
        ``d Delta_bar = dW^T h_L + W^T dh_L``."""
        dh = dx_nn
        for j, V in enumerate(state.V):
            dz = _vecmat(cache.inputs[j], rates.V[j]) + _vecmat(dh, V)
            dh = torch.cat([torch.zeros_like(dz[..., :1]), cache.ds[j] * dz], dim=-1)
        return _vecmat(cache.h, rates.W) + _vecmat(dh, state.W)

    def step(self, state: DeepState, rates: DeepState, dt: Tensor, gains: MLPGains) -> DeepState:
        V = tuple(retract(V + dt * dV, gains.V_max) for V, dV in zip(state.V, rates.V, strict=True))
        return DeepState(V, retract(state.W + dt * rates.W, gains.W_max))

    def weight_norms(self, state: DeepState) -> dict[str, Tensor]:
        return {**{f"V{j + 1}": frobenius(V) for j, V in enumerate(state.V)}, "W": frobenius(state.W)}
