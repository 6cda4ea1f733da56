"""Controllers by registry name.

To add one: a class implementing :class:`~quadnn.controllers.protocol.Controller` (subclass
:class:`GeometricController` for its helpers) and a builder ``(vehicle, controller, networks) ->
controller`` registered with ``@register("name", options=OptionsDataclass)``, plus
``conf/controller/<name>.yaml`` with ``name: <name>`` (and its ``options:``). The options
dataclass holds the controller's own config keys (``controller.options.*``), each with its range
(:func:`quadnn.ranges.num`) and a ``validate(prefix)``; the builder reads them, resolved, as
``params.options``. Both backends of :mod:`quadnn.period` then run it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, is_dataclass
from typing import TypeVar

from quadnn.controllers.adaptive import AdaptiveController, AdaptiveOptions
from quadnn.controllers.geometric import GeometricController, GeometricParams, geometric_control
from quadnn.controllers.integral import IntegralController, IntegralOptions
from quadnn.controllers.l1 import L1Controller, L1Options
from quadnn.controllers.protocol import Controller, ControlOutput
from quadnn.params import ControllerParams, NetworksParams, Vehicle
from quadnn.registry import CONTROLLERS as CONTROLLERS  # name -> builder(vehicle, controller params, networks)


@dataclass(frozen=True)
class NoOptions:
    """The options of a controller without keys of its own (``controller.options`` must be empty)."""

    def validate(self, prefix: str) -> None:
        pass


#: a controller builder ``(vehicle, controller params, networks) -> controller``
Builder = Callable[[Vehicle, ControllerParams, NetworksParams], Controller]
_B = TypeVar("_B", bound=Builder)


def register(name: str, options: type = NoOptions, replace: bool = False) -> Callable[[_B], _B]:
    """``@register("name", options=Dataclass)`` on a builder ``(vehicle, params, networks) -> controller``;
    a name that is taken is refused unless ``replace=True`` (:class:`quadnn.registry.Registry`)."""

    def deco(builder: _B) -> _B:
        CONTROLLERS.add(name, builder, replace=replace)
        setattr(builder, "Options", options)  # noqa: B010 (read by quadnn.config's validation)
        return builder

    return deco


@register("geometric")
def _geometric(vehicle: Vehicle, params: ControllerParams, networks: NetworksParams) -> GeometricController:
    return GeometricController(vehicle.m, vehicle.J, vehicle.g, params.gains, params.acceleration)


@register("adaptive", options=AdaptiveOptions)
def _adaptive(vehicle: Vehicle, params: ControllerParams, networks: NetworksParams) -> AdaptiveController:
    return AdaptiveController(
        vehicle.m, vehicle.J, vehicle.g, params.gains, networks.position, networks.attitude, params.delta_rate,
        params.acceleration, params.options,
    )  # fmt: skip


@register("geometric_integral", options=IntegralOptions)
def _integral(vehicle: Vehicle, params: ControllerParams, networks: NetworksParams) -> IntegralController:
    return IntegralController(vehicle.m, vehicle.J, vehicle.g, params.gains, params.options, params.acceleration)


@register("l1", options=L1Options)
def _l1(vehicle: Vehicle, params: ControllerParams, networks: NetworksParams) -> L1Controller:
    return L1Controller(vehicle.m, vehicle.J, vehicle.g, params.gains, params.options, params.acceleration)


def make_controller(vehicle: Vehicle, params: ControllerParams, networks: NetworksParams | None = None) -> Controller:
    """Build ``params.name`` for ``vehicle``; ``networks`` (resolved) if it uses them."""
    if not isinstance(params.options, CONTROLLERS[params.name].Options):
        params = params.resolve()  # (a Run's controller is resolved once by quadnn.config.build)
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
    "IntegralController",
    "L1Controller",
    "NoOptions",
    "geometric_control",
    "make_controller",
    "register",
]
