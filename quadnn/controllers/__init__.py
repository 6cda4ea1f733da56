"""Controllers by registry name. To add one: a class with ``reset(seeds)``,
``__call__(x, v, R, Omega, xd, b1d) -> ControlOutput``, ``advance(dt)`` and ``weight_norms()``,
and a builder registered in :data:`CONTROLLERS`."""

from __future__ import annotations

from collections.abc import Callable

import torch

from quadnn.controllers.adaptive import AdaptiveController
from quadnn.controllers.geometric import ControlOutput, GeometricController, geometric_control

CONTROLLERS: dict[str, Callable] = {}


def register(name: str):
    def deco(fn):
        CONTROLLERS[name] = fn
        return fn

    return deco


@register("geometric")
def _geometric(params, networks, m: float, J: torch.Tensor, g: float) -> GeometricController:
    return GeometricController(m, J, g, params.gains)


@register("adaptive")
def _adaptive(params, networks, m: float, J: torch.Tensor, g: float) -> AdaptiveController:
    return AdaptiveController(m, J, g, params.gains, networks.position, networks.attitude)


def make_controller(params, networks, m: float, J: torch.Tensor, g: float):
    """Build ``params.name`` with its gains; ``networks`` (:class:`~quadnn.params.NetworksParams`) if it uses them."""
    if params.name not in CONTROLLERS:
        raise KeyError(f"unknown controller {params.name!r}; known: {sorted(CONTROLLERS)}")
    return CONTROLLERS[params.name](params, networks, m, J, g)


__all__ = [
    "CONTROLLERS",
    "ControlOutput",
    "GeometricController",
    "AdaptiveController",
    "geometric_control",
    "make_controller",
    "register",
]
