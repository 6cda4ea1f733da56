"""No approximator: ``Delta_bar = 0`` and nothing adapted (``architecture: none``).

For ablations: ``network.attitude.architecture=none`` flies the adaptive controller with the
position network only (``conf/variant/adaptive_position_only.yaml``), the attitude loop then
being the plain geometric one. ``features`` still names the slot's input (unused), so the slot
keeps its shape; ``c`` is kept for the other network's error signal and the stability check.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import torch
from torch import Tensor, nn

from quadnn.nn.approximator import register
from quadnn.ranges import check_names, num


@dataclass(frozen=True)
class ZeroParams:
    """Config keys of ``architecture: none``."""

    architecture: str = "none"
    features: str = "state"  # registry name, quadnn.nn.features (evaluated, not used)
    c: float = num(1.0, gt=0)  # c1 or c2 of eq. a1a2 (no law reads it here)

    def validate(self, prefix: str) -> None:
        check_names(self, prefix)


@register("none")
class Zero(nn.Module):
    """``Delta_bar = 0``; no state, no gains, no weight-norm columns."""

    Params = ZeroParams

    def __init__(self, params: ZeroParams, n_in: int, n_out: int) -> None:
        super().__init__()
        self.params, self.n_in, self.n_out = params, n_in, n_out

    def structure(self) -> tuple:
        return ("none", self.n_in, self.n_out)

    def plugins(self) -> tuple:
        return (type(self),)

    def gains(self) -> tuple:
        return ()

    def initial_state(self, generators: Sequence[torch.Generator]) -> tuple:
        return ()

    def forward(self, x_nn: Tensor, state: tuple[()]) -> tuple[Tensor, None]:
        return torch.zeros(*x_nn.shape[:-1], self.n_out, dtype=x_nn.dtype), None

    def rates(self, x_nn: Tensor, a: Tensor, cache: None, state: tuple[()], gains: tuple[()]) -> tuple:
        return ()

    def estimate_rate(self, x_nn: Tensor, dx_nn: Tensor, cache: None, state: tuple[()], rates: tuple[()]) -> Tensor:
        return torch.zeros(*x_nn.shape[:-1], self.n_out, dtype=x_nn.dtype)

    def step(self, state: tuple[()], rates: tuple[()], dt: Tensor, gains: tuple[()]) -> tuple:
        return ()

    def weight_norms(self, state: tuple[()]) -> dict[str, Tensor]:
        return {}
