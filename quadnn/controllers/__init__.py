"""Controllers by registry name.

To add one: a class with ``name``, ``structure()`` (what its graph depends on besides tensors),
``parameters(dt) -> (P,)`` (the numbers its law reads), ``initial_state(seeds) -> tuple of
(B, ...)`` tensors and a pure ``law(x, v, R, Omega, xd, b1d, state, p) -> (ControlOutput,
next_state)`` written in batched torch ops (see :class:`GeometricController`), and a builder
registered in :data:`CONTROLLERS`. Both backends of :mod:`quadnn.period` then run it.
"""

from __future__ import annotations

import torch

from quadnn.controllers.adaptive import AdaptiveController
from quadnn.controllers.geometric import ControlOutput, GeometricController, geometric_control
from quadnn.registry import Registry

CONTROLLERS = Registry("controller")  # name -> builder(params, networks, m, J, g)
register = CONTROLLERS.register


@register("geometric")
def _geometric(params, networks, m: float, J: torch.Tensor, g: float) -> GeometricController:
    return GeometricController(m, J, g, params.gains)


@register("adaptive")
def _adaptive(params, networks, m: float, J: torch.Tensor, g: float) -> AdaptiveController:
    return AdaptiveController(m, J, g, params.gains, networks.position, networks.attitude)


def make_controller(params, networks, m: float, J: torch.Tensor, g: float):
    """Build ``params.name`` with its gains; ``networks`` (:class:`~quadnn.params.NetworksParams`) if it uses them."""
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
