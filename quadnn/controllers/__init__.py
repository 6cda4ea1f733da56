"""Controllers by registry name.

To add one: a class implementing :class:`~quadnn.controllers.protocol.Controller` (subclass
:class:`GeometricController` for its helpers) and a builder ``(vehicle, controller, networks) ->
controller`` registered with ``@register("name")``, plus ``conf/controller/<name>.yaml`` with
``name: <name>``. Both backends of :mod:`quadnn.period` then run it.
"""

from __future__ import annotations

from dataclasses import is_dataclass
from typing import Any

from quadnn.controllers.adaptive import AdaptiveController
from quadnn.controllers.geometric import GeometricController, GeometricParams, geometric_control
from quadnn.controllers.protocol import Controller, ControlOutput
from quadnn.params import ControllerParams, NetworksParams, Vehicle
from quadnn.registry import Registry

CONTROLLERS = Registry("controller")  # name -> builder(vehicle, controller params, resolved networks)
register = CONTROLLERS.register


@register("geometric")
def _geometric(vehicle: Vehicle, params: ControllerParams, networks: NetworksParams) -> GeometricController:
    return GeometricController(vehicle.m, vehicle.J, vehicle.g, params.gains)


@register("adaptive")
def _adaptive(vehicle: Vehicle, params: ControllerParams, networks: NetworksParams) -> AdaptiveController:
    return AdaptiveController(
        vehicle.m, vehicle.J, vehicle.g, params.gains, networks.position, networks.attitude, params.delta_rate
    )


def make_controller(vehicle: Vehicle, params: ControllerParams, networks: NetworksParams | None = None) -> Any:
    """Build ``params.name`` for ``vehicle``; ``networks`` (resolved) if it uses them."""
    nets = networks or NetworksParams()
    if not (is_dataclass(nets.position) and is_dataclass(nets.attitude)):  # config nodes: resolve them here
        nets = nets.resolve()  # (a Run's networks are resolved, and validated, once by quadnn.config.build)
    return CONTROLLERS[params.name](vehicle, params, nets)


__all__ = [
    "CONTROLLERS",
    "ControlOutput",
    "Controller",
    "GeometricController",
    "GeometricParams",
    "AdaptiveController",
    "geometric_control",
    "make_controller",
    "register",
]
