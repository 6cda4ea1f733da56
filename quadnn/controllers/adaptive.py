"""The geometric adaptive controller: eqs. f, A, Mc with two adaptive networks (Sec. ANN, eqs. a1a2)."""

from __future__ import annotations

import torch
from torch import Tensor

from quadnn.controllers.geometric import ControlOutput, geometric_control
from quadnn.nn.adaptive import AdaptiveNetwork
from quadnn.nn.features import FEATURES
from quadnn.params import GeometricGains, NetworkParams


def _network(p: NetworkParams) -> tuple[AdaptiveNetwork, object]:
    n_in, fn = FEATURES[p.features]
    net = AdaptiveNetwork(
        n_in, p.hidden, 3, p.activation, p.gamma_w, p.gamma_v, p.kappa, p.W_max, p.V_max, p.init_scale
    )
    return net, fn


class AdaptiveController:
    """Geometric controller plus ``Delta_bar_1`` (position) and ``Delta_bar_2`` (attitude) networks.

    Call order per control step: ``out = ctrl(...)`` (evaluates the networks on the current
    state and stores their weight rates), then ``ctrl.advance(dt)`` integrates the weights.
    The networks' inputs use the errors of the previous evaluation where a feature needs them
    (``errors``, ``attitude_errors``); the paper's features do not.
    """

    name = "adaptive"

    def __init__(
        self,
        m: float,
        J: Tensor,
        g: float,
        gains: GeometricGains,
        position: NetworkParams,
        attitude: NetworkParams,
    ) -> None:
        self.m, self.J, self.g, self.gains = m, J, g, gains
        self.net1, self._feat1 = _network(position)
        self.net2, self._feat2 = _network(attitude)
        self.c1, self.c2 = position.c, attitude.c
        self._rates = None
        self._errors = None

    def reset(self, seeds: list[int] | None = None) -> None:
        """Initial weights: one seeded generator per vehicle (batch ``(len(seeds),)``), shared by both nets."""
        gens = None if seeds is None else [torch.Generator().manual_seed(int(s)) for s in seeds]
        self.net1.reset(gens)
        self.net2.reset(gens)
        self._rates = None
        self._errors = None

    def __call__(self, x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, xd: Tensor, b1d: Tensor) -> ControlOutput:
        z = torch.zeros_like(x)
        errs = self._errors or (z, z, z, z)
        x1 = self._feat1(x, v, R, Omega, *errs)
        x2 = self._feat2(x, v, R, Omega, *errs)
        D1, h1 = self.net1(x1)
        D2, h2 = self.net2(x2)
        g = self.gains
        out = geometric_control(x, v, R, Omega, xd, b1d, self.m, self.J, self.g, g.kx, g.kv, g.kR, g.kOmega, D1, D2)
        a1 = out.ev + self.c1 * out.ex  # eq. a1a2
        a2 = out.eOmega + self.c2 * out.eR
        self._rates = (self.net1.rates(x1, a1, h1), self.net2.rates(x2, a2, h2))
        self._errors = (out.ex, out.ev, out.eR, out.eOmega)
        return out

    def advance(self, dt: float) -> None:
        if self._rates is None:
            return
        (dW1, dV1), (dW2, dV2) = self._rates
        self.net1.advance(dW1, dV1, dt)
        self.net2.advance(dW2, dV2, dt)

    def weight_norms(self) -> dict[str, Tensor]:
        W1, V1 = self.net1.norms()
        W2, V2 = self.net2.norms()
        return {"W1": W1, "V1": V1, "W2": W2, "V2": V2}
