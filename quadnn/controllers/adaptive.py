"""The geometric adaptive controller: eqs. f, A, Mc with two adaptive approximators (Sec. ANN, eqs. a1a2)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import torch
from torch import Tensor

from quadnn import tree
from quadnn.controllers.geometric import AccelState, GeometricController, GeometricParams, geometric_control
from quadnn.controllers.protocol import ControlOutput
from quadnn.nn.approximator import Approximator, ApproximatorParams, make_approximator, norm_column
from quadnn.nn.features import FEATURE_RATES, FEATURES
from quadnn.params import GeometricGains
from quadnn.ranges import ConfigError
from quadnn.tree import PyTree

NETWORKS = ("1", "2")  # i = 1 position (Delta_bar_1), i = 2 attitude (Delta_bar_2)


@dataclass(frozen=True)
class AdaptiveOptions:
    """``controller.options`` of ``adaptive``.

    ``anti_windup``: the adaptation's anti-windup. While the allocation has to limit
    the rotor speeds, what the vehicle does is not what the law commanded, so the tracking error
    no longer measures the estimate's error: the gradient laws would integrate the actuators'
    shortfall into the weights, which then demand still more than the rotors give (the runaway
    of issue 11: ``||W1||`` at its bound in 3 s, the thrust demand at 4x hover). Each period's
    weight step is scaled by the allocation's ``authority`` (1 unsaturated, towards 0 as less of
    the command is delivered; :mod:`quadnn.allocation`): frozen when nothing gets through. Scaled
    rather than switched, so the law stays continuous in the state (a switch on the saturation
    flag turns round-off into different flights: 4e-5 m between a batch and a single run).
    """

    anti_windup: bool = True

    def validate(self, prefix: str) -> None:
        if not isinstance(self.anti_windup, bool):
            raise ConfigError(f"{prefix}.anti_windup = {self.anti_windup!r}: allowed [true, false]")


class AdaptiveParams(NamedTuple):
    """The geometric law's parameters, each network's gains and ``c_i`` (eq. a1a2), and ``dt``."""

    geometric: GeometricParams
    position: PyTree  # the position approximator's gains (Approximator.gains)
    attitude: PyTree
    c1: Tensor
    c2: Tensor
    dt: Tensor  # s, the control period (explicit Euler step of the laws)


class AdaptiveState(NamedTuple):
    """Per vehicle: each approximator's state (any pytree) and the previous period's errors."""

    position: PyTree  # the position approximator's state (Approximator.initial_state)
    attitude: PyTree
    errors: Tensor  # (B, 12) e_x, e_v, e_R, e_Omega of the previous period (the error features read it)
    accel: AccelState  # the measured acceleration's state (GeometricController.acceleration_state)


class AdaptiveController(GeometricController):
    """Geometric controller plus the ``Delta_bar_1`` (position) and ``Delta_bar_2`` (attitude) approximators.

    ``position`` and ``attitude`` are resolved network parameter dataclasses (any registered
    architecture, :mod:`quadnn.nn.approximator`). One :meth:`law` evaluates both approximators on
    the current state, the control, and the approximators' states for the next period by one
    explicit Euler step of their projected laws.
    """

    name = "adaptive"

    def __init__(
        self, m: float, J: Sequence[float], g: float, gains: GeometricGains | None, position: ApproximatorParams,
        attitude: ApproximatorParams, delta_rate: bool = True,
        acceleration: str = "measured", options: AdaptiveOptions | None = None,
    ) -> None:  # fmt: skip
        super().__init__(m, J, g, gains, acceleration)
        self.options = options or AdaptiveOptions()
        self.net_params = (position, attitude)
        self.delta_rate = delta_rate  # d Delta_bar_1/dt in dA, ddA (False: the earlier approximation, for comparison)
        self.features = tuple(FEATURES[p.features] for p in self.net_params)
        self.feature_rates = tuple(FEATURE_RATES.get(p.features) for p in self.net_params)
        self.nets: tuple[Approximator, ...] = tuple(
            make_approximator(p, n_in, 3) for p, (n_in, _) in zip(self.net_params, self.features, strict=True)
        )

    def parameters(self, dt: float) -> AdaptiveParams:
        c1, c2, dt_ = (torch.tensor(float(v), dtype=torch.float64) for v in (*(p.c for p in self.net_params), dt))
        return AdaptiveParams(self.geometric_parameters(dt), self.nets[0].gains(), self.nets[1].gains(), c1, c2, dt_)

    def structure(self) -> tuple:
        nets = tuple((p.features, net.structure()) for p, net in zip(self.net_params, self.nets, strict=True))
        return (self.name, self.acceleration, self.delta_rate, self.options.anti_windup, *nets)

    def plugins(self) -> tuple:
        feats = [f for (_, fn), rate in zip(self.features, self.feature_rates, strict=True) for f in (fn, rate) if f]
        return super().plugins() + tuple(x for net in self.nets for x in net.plugins()) + tuple(feats)

    def initial_state(self, seeds: Sequence[int]) -> AdaptiveState:
        """Each approximator's seeded state (one generator per vehicle, shared by both, position
        first); zero errors."""
        gens = [torch.Generator().manual_seed(int(s)) for s in seeds]
        pos, att = (net.initial_state(gens) for net in self.nets)
        errors = torch.zeros(len(seeds), 12, dtype=torch.float64)
        return AdaptiveState(pos, att, errors, self.acceleration_state(len(seeds)))

    def log_columns(self) -> tuple[str, ...]:
        gens = [torch.Generator().manual_seed(0)]
        return tuple(
            norm_column(k, i)
            for i, net in zip(NETWORKS, self.nets, strict=True)
            for k in net.weight_norms(net.initial_state(gens))
        )

    def law(
        self, x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, xd: Tensor, b1d: Tensor, state: AdaptiveState,
        p: AdaptiveParams,
    ) -> tuple[ControlOutput, AdaptiveState]:  # fmt: skip
        errs = state.errors.unflatten(-1, (4, 3)).unbind(-2)
        (_, feat1), (_, feat2) = self.features
        net1, net2 = self.nets
        x1 = feat1(x, v, R, Omega, *errs)
        x2 = feat2(x, v, R, Omega, *errs)
        D1, h1 = net1.forward(x1, state.position)  # eq. OENN, Delta_bar_1
        D2, h2 = net2.forward(x2, state.attitude)  # Delta_bar_2
        a1 = (v - xd[..., 1, :]) + p.c1 * (x - xd[..., 0, :])  # eq. a1a2: e_v + c1 e_x
        r1 = net1.rates(x1, a1, h1, state.position, p.position)  # eqs. Wdot, Vdot, projected
        rate1 = self.feature_rates[0]

        def dD1(dv: Tensor) -> Tensor:  # d Delta_bar_1 / dt for dA (docs/model.md section 3)
            dx1 = rate1(x, v, R, Omega, dv, xd) if rate1 is not None else torch.zeros_like(x1)
            return net1.estimate_rate(x1, dx1, h1, state.position, r1)

        meas = self.measured(state.accel, v, R, p.geometric, D1)
        out = geometric_control(x, v, R, Omega, xd, b1d, p.geometric, D1, D2, dD1 if self.delta_rate else None, meas)
        a2 = out.eOmega + p.c2 * out.eR
        r2 = net2.rates(x2, a2, h2, state.attitude, p.attitude)
        for i, net, s in zip(NETWORKS, self.nets, (state.position, state.attitude), strict=True):
            out.extra.update({norm_column(k, i): n for k, n in net.weight_norms(s).items()})
        nxt = AdaptiveState(
            net1.step(state.position, r1, p.dt, p.position),
            net2.step(state.attitude, r2, p.dt, p.attitude),
            torch.cat([out.ex, out.ev, out.eR, out.eOmega], -1),
            self.measure(state.accel, v, out, R, meas),
        )
        return out, nxt

    def on_allocation(
        self, state: AdaptiveState, nxt: AdaptiveState, authority: Tensor, thrust: Tensor
    ) -> AdaptiveState:
        """The allocated ``thrust`` into the measured acceleration (as the geometric controller),
        then anti-windup (:class:`AdaptiveOptions`): each network's step scaled by ``authority (B,)``."""
        nxt = self.delivered(nxt, thrust)
        if not self.options.anti_windup:
            return nxt

        def keep(old: Tensor, new: Tensor) -> Tensor:
            return old + authority.reshape(-1, *([1] * (new.dim() - 1))) * (new - old)

        pos, att = tree.map_tensors(keep, (state.position, state.attitude), (nxt.position, nxt.attitude))
        return nxt._replace(position=pos, attitude=att)
