"""Gaussian radial basis functions with fixed centres and widths; output weights adapted.

``Delta_bar = W^T phi(x)``, ``phi = [1, phi_1 .. phi_K]``,
``phi_k = exp(-||x - c_k||^2 / (2 width^2))`` over the features ``x`` (``x_nn`` without its
leading 1). Linear in the parameters, so the adaptive law is the output-layer law of eq. Wdot
with ``sigma = phi`` and no ``sigma'`` term: ``dW = -gamma_w (phi a^T + kappa W)``, projected onto
``||W||_F <= W_max`` (Ioannou & Sun).

Centres: the first ``centres`` points of the (unscrambled, so deterministic) Sobol sequence,
scaled to the box ``[-spread, spread]`` on every feature. They and the width are fixed (not
adapted): they are part of the architecture, so the compiled backend bakes them into the graph
and a new ``spread``, ``width`` or ``centres`` builds a new artifact (the gains stay inputs).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import torch
from torch import Tensor, nn

from quadnn.nn.adaptive import project, retract
from quadnn.nn.approximator import frobenius, register
from quadnn.ranges import check_names, num


@dataclass(frozen=True)
class RBFParams:
    """Config keys of ``architecture: rbf`` (``network.position`` / ``network.attitude``)."""

    architecture: str = "rbf"
    features: str = "state"  # registry name, quadnn.nn.features
    centres: int = num(64, ge=1, le=4096, integer=True)  # K, number of basis functions
    spread: float = num(3.0, gt=0)  # the centres fill [-spread, spread] on every feature (feature units)
    width: float = num(1.5, gt=0)  # Gaussian width (feature units)
    gamma_w: float = num(4.0, gt=0)  # adaptation gain (conf/network/rbf.yaml flies the same)
    kappa: float = num(0.001, ge=0)  # sigma-modification
    W_max: float = num(30.0, gt=0)  # ||W|| <= W_max
    c: float = num(1.0, gt=0)  # c1 or c2 of the error signal a_i (eq. a1a2)

    def validate(self, prefix: str) -> None:
        check_names(self, prefix)


class RBFGains(NamedTuple):
    gamma_w: Tensor
    kappa: Tensor
    W_max: Tensor


class RBFState(NamedTuple):
    W: Tensor  # (*b, K + 1, N3)


class RBFCache(NamedTuple):
    phi: Tensor  # (*b, K + 1), the basis with its leading 1
    diff: Tensor  # (*b, K, N1), x - c_k


def sobol_centres(n: int, dim: int, spread: float) -> Tensor:
    """The first ``n`` Sobol points in ``[-spread, spread]^dim`` (deterministic), ``(n, dim)``."""
    pts = torch.quasirandom.SobolEngine(dim, scramble=False).draw(n, dtype=torch.float64)
    return spread * (2 * pts - 1)


@register("rbf")
class RBF(nn.Module):
    """Gaussian RBF :class:`~quadnn.nn.approximator.Approximator`; ``W`` starts at zero."""

    Params = RBFParams

    def __init__(self, params: RBFParams, n_in: int, n_out: int) -> None:
        super().__init__()
        self.params, self.n_in, self.n_out = params, n_in, n_out

        self.centres = sobol_centres(params.centres, n_in, params.spread)  # (K, N1), fixed
        self.inv_2w2 = 1.0 / (2.0 * params.width * params.width)

    def structure(self) -> tuple:
        p = self.params
        return ("rbf", self.n_in, p.centres, repr(p.spread), repr(p.width), self.n_out)

    def plugins(self) -> tuple:
        return (type(self),)

    def gains(self) -> RBFGains:
        p = self.params
        return RBFGains(*(torch.tensor(float(v), dtype=torch.float64) for v in (p.gamma_w, p.kappa, p.W_max)))

    def initial_state(self, generators: Sequence[torch.Generator]) -> RBFState:
        return RBFState(torch.zeros(len(generators), self.params.centres + 1, self.n_out, dtype=torch.float64))

    def forward(self, x_nn: Tensor, state: RBFState) -> tuple[Tensor, RBFCache]:
        diff = x_nn[..., 1:].unsqueeze(-2) - self.centres.to(x_nn)  # (*b, K, N1)
        g = torch.exp(-(diff * diff).sum(-1) * self.inv_2w2)
        phi = torch.cat([torch.ones_like(g[..., :1]), g], dim=-1)
        return (phi.unsqueeze(-1) * state.W).sum(-2), RBFCache(phi, diff)

    def rates(self, x_nn: Tensor, a: Tensor, cache: RBFCache, state: RBFState, gains: RBFGains) -> RBFState:
        dW = -gains.gamma_w * (cache.phi.unsqueeze(-1) * a.unsqueeze(-2) + gains.kappa * state.W)
        return RBFState(project(state.W, dW, gains.W_max))

    def estimate_rate(self, x_nn: Tensor, dx_nn: Tensor, cache: RBFCache, state: RBFState, rates: RBFState) -> Tensor:
        """``dW^T phi + W^T dphi``, ``dphi_k = -phi_k (x - c_k) . dx / width^2``."""
        dg = -2 * self.inv_2w2 * cache.phi[..., 1:] * (cache.diff * dx_nn[..., 1:].unsqueeze(-2)).sum(-1)
        dphi = torch.cat([torch.zeros_like(dg[..., :1]), dg], dim=-1)
        return (cache.phi.unsqueeze(-1) * rates.W).sum(-2) + (dphi.unsqueeze(-1) * state.W).sum(-2)

    def step(self, state: RBFState, rates: RBFState, dt: Tensor, gains: RBFGains) -> RBFState:
        return RBFState(retract(state.W + dt * rates.W, gains.W_max))

    def weight_norms(self, state: RBFState) -> dict[str, Tensor]:
        return {"W": frobenius(state.W)}
