"""The geometric adaptive controller: eqs. f, A, Mc with two adaptive networks (Sec. ANN, eqs. a1a2)."""

from __future__ import annotations

import torch
from torch import Tensor

from quadnn.controllers.geometric import ControlOutput, GeometricController, geometric_control
from quadnn.nn import adaptive as ann
from quadnn.nn.adaptive import AdaptiveNetwork
from quadnn.nn.features import FEATURES
from quadnn.params import GeometricGains, NetworkParams

NET_PARAMETERS = ("c", "gamma_w", "gamma_v", "kappa", "W_max", "V_max")


class AdaptiveController(GeometricController):
    """Geometric controller plus ``Delta_bar_1`` (position) and ``Delta_bar_2`` (attitude) networks.

    State per vehicle: the weights ``W1, V1, W2, V2`` and the errors ``(e_x, e_v, e_R, e_Omega)``
    of the previous period, which the ``errors`` / ``attitude_errors`` features read (the paper's
    features do not). One :meth:`law` evaluates both networks on the current state, the control,
    and the weights of the next period by one explicit Euler step of the projected laws.
    """

    name = "adaptive"
    PARAMETERS = (
        GeometricController.PARAMETERS
        + tuple(f"{k}_1" for k in NET_PARAMETERS)
        + tuple(f"{k}_2" for k in NET_PARAMETERS)
        + ("dt",)
    )

    def __init__(
        self,
        m: float,
        J: Tensor,
        g: float,
        gains: GeometricGains,
        position: NetworkParams,
        attitude: NetworkParams,
    ) -> None:
        super().__init__(m, J, g, gains)
        self.nets = []
        for p in (position, attitude):
            n_in, fn = FEATURES[p.features]
            net = AdaptiveNetwork(
                n_in, p.hidden, 3, p.activation, p.gamma_w, p.gamma_v, p.kappa, p.W_max, p.V_max, p.init_scale
            )
            self.nets.append((p, net, fn))

    def parameters(self, dt: float) -> Tensor:
        nets = [float(getattr(p, k)) for p, _, _ in self.nets for k in NET_PARAMETERS]
        return torch.cat([super().parameters(dt), torch.tensor([*nets, dt], dtype=torch.float64)])

    def structure(self) -> tuple:
        return (self.name,) + tuple((p.features, p.hidden, p.activation) for p, _, _ in self.nets)

    def plugins(self) -> tuple:
        return super().plugins() + tuple(x for _, net, fn in self.nets for x in (type(net.activation), fn))

    def initial_state(self, seeds: list[int]) -> tuple[Tensor, ...]:
        """Zero ``W``; seeded Gaussian ``V`` (one generator per vehicle, shared by both nets); zero errors."""
        gens = [torch.Generator().manual_seed(int(s)) for s in seeds]
        weights = []
        for _, net, _ in self.nets:
            net.reset(gens)
            weights += [net.W.clone(), net.V.clone()]
        return (*weights, torch.zeros(len(seeds), 12, dtype=torch.float64))

    def law(self, x, v, R, Omega, xd, b1d, state: tuple[Tensor, ...], p: Tensor):
        W1, V1, W2, V2, e_prev = state
        n = len(GeometricController.PARAMETERS)
        c1, gw1, gv1, k1, Wm1, Vm1, c2, gw2, gv2, k2, Wm2, Vm2, dt = p[n:].unbind(0)
        (_, net1, feat1), (_, net2, feat2) = self.nets
        errs = e_prev.unflatten(-1, (4, 3)).unbind(-2)
        x1 = feat1(x, v, R, Omega, *errs)
        x2 = feat2(x, v, R, Omega, *errs)
        D1, h1 = ann.forward(x1, W1, V1, net1.activation)  # eq. OENN, Delta_bar_1
        D2, h2 = ann.forward(x2, W2, V2, net2.activation)  # Delta_bar_2
        out: ControlOutput = geometric_control(x, v, R, Omega, xd, b1d, *self.unpack(p), D1, D2)
        a1 = out.ev + c1 * out.ex  # eq. a1a2
        a2 = out.eOmega + c2 * out.eR
        dW1, dV1 = ann.rates(x1, a1, h1, W1, V1, gw1, gv1, k1, Wm1, Vm1)  # eqs. Wdot, Vdot, projected
        dW2, dV2 = ann.rates(x2, a2, h2, W2, V2, gw2, gv2, k2, Wm2, Vm2)
        W1n, V1n = ann.euler_step(W1, dW1, V1, dV1, dt, Wm1, Vm1)
        W2n, V2n = ann.euler_step(W2, dW2, V2, dV2, dt, Wm2, Vm2)
        out.weight_norms = torch.stack([_norm(W1), _norm(V1), _norm(W2), _norm(V2)], -1)
        e = torch.cat([out.ex, out.ev, out.eR, out.eOmega], -1)
        return out, (W1n, V1n, W2n, V2n, e)


def _norm(Z: Tensor) -> Tensor:
    """Frobenius norm over the last two axes, ``(*b, r, c) -> (*b,)``."""
    return (Z * Z).sum((-1, -2)).sqrt()
