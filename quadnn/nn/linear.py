"""A linear-in-the-parameters approximator on a fixed basis: the features themselves.

``Delta_bar = W^T phi(x)`` with ``phi = x_nn = [1, features]`` (as in Neural-Fly's online
stage, with the features as the basis). The adaptive law is the output-layer law of eq. Wdot
with ``sigma = phi`` (no hidden layer, so no ``sigma'`` term):
``dW = -gamma_w (phi a^T + kappa W)``, projected onto ``||W||_F <= W_max`` (Ioannou & Sun).

Also the worked example of docs/extending.md: one module (parameters dataclass + a class
implementing :class:`~quadnn.nn.approximator.Approximator`) and one config file,
``conf/network/linear.yaml``.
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
class LinearParams:
    """Config keys of ``architecture: linear`` (``network.position`` / ``network.attitude``)."""

    architecture: str = "linear"
    features: str = "state"  # registry name, quadnn.nn.features: the basis phi
    gamma_w: float = num(2.0, gt=0)  # adaptation gain
    kappa: float = num(0.01, ge=0)  # sigma-modification
    W_max: float = num(30.0, gt=0)  # ||W|| <= W_max
    c: float = num(1.0, gt=0)  # c1 or c2 of the error signal a_i (eq. a1a2)

    def validate(self, prefix: str) -> None:
        check_names(self, prefix)


class LinearGains(NamedTuple):
    gamma_w: Tensor
    kappa: Tensor
    W_max: Tensor


class LinearState(NamedTuple):
    W: Tensor  # (*b, N1 + 1, N3)


@register("linear")
class Linear(nn.Module):
    """``Delta_bar = W^T x_nn``, ``W`` adapted by the projected gradient law; starts at zero."""

    Params = LinearParams

    def __init__(self, params: LinearParams, n_in: int, n_out: int) -> None:
        super().__init__()
        self.params, self.n_in, self.n_out = params, n_in, n_out

    def structure(self) -> tuple:
        return ("linear", self.n_in, self.n_out)

    def plugins(self) -> tuple:
        return (type(self),)

    def gains(self) -> LinearGains:
        p = self.params
        return LinearGains(*(torch.tensor(float(v), dtype=torch.float64) for v in (p.gamma_w, p.kappa, p.W_max)))

    def initial_state(self, generators: Sequence[torch.Generator]) -> LinearState:
        return LinearState(torch.zeros(len(generators), self.n_in + 1, self.n_out, dtype=torch.float64))

    def forward(self, x_nn: Tensor, state: LinearState) -> tuple[Tensor, None]:
        return (x_nn.unsqueeze(-1) * state.W).sum(-2), None

    def rates(self, x_nn: Tensor, a: Tensor, cache: None, state: LinearState, gains: LinearGains) -> LinearState:
        dW = -gains.gamma_w * (x_nn.unsqueeze(-1) * a.unsqueeze(-2) + gains.kappa * state.W)
        return LinearState(project(state.W, dW, gains.W_max))

    def estimate_rate(self, x_nn: Tensor, dx_nn: Tensor, cache: None, state: LinearState, rates: LinearState) -> Tensor:
        """``d/dt [W^T x] = dW^T x + W^T dx``."""
        return (x_nn.unsqueeze(-1) * rates.W).sum(-2) + (dx_nn.unsqueeze(-1) * state.W).sum(-2)

    def step(self, state: LinearState, rates: LinearState, dt: Tensor, gains: LinearGains) -> LinearState:
        return LinearState(retract(state.W + dt * rates.W, gains.W_max))

    def weight_norms(self, state: LinearState) -> dict[str, Tensor]:
        return {"W": frobenius(state.W)}
