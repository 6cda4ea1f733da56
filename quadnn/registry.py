"""Name -> part tables, every one of quadnn's: controllers, network architectures, activations,
network features, trajectories, wind models, sensors, estimators.

The tables live here, below every module that checks a name, and each knows its ``home``: the
module whose import registers the built-ins. A table imports its home on its first read, so a
parameter dataclass can check ``controller.name`` or ``network.activation`` against the table
without importing the parts (which import the dataclasses: the cycle this breaks). Plug-ins add
to the tables when ``plugins=`` imports them (:mod:`quadnn.plugins`).
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Callable, Iterator, MutableMapping
from typing import Any


class DuplicateError(ValueError):
    """A name registered twice without ``replace=True``; the message names both definitions."""


def where(obj: Any) -> str:
    """``module.qualname (file:line)`` of a registered object, for messages."""
    target = obj[-1] if isinstance(obj, tuple) else obj  # features store (n_in, fn)
    name = f"{getattr(target, '__module__', '?')}.{getattr(target, '__qualname__', type(target).__name__)}"
    try:
        return f"{name} ({inspect.getsourcefile(target)}:{inspect.getsourcelines(target)[1]})"
    except (TypeError, OSError):
        return name


def _same_definition(a: Any, b: Any) -> bool:
    """The same definition executed again (a module reloaded): same module and qualified name."""
    a, b = (x[-1] if isinstance(x, tuple) else x for x in (a, b))
    return (getattr(a, "__module__", None), getattr(a, "__qualname__", None)) == (
        getattr(b, "__module__", None),
        getattr(b, "__qualname__", None),
    ) and getattr(a, "__qualname__", None) is not None


class Registry(MutableMapping[str, Any]):
    """A name -> part table filled by the :meth:`register` decorator; a missing name fails listing
    the known ones.

    Registering a name that is taken raises :class:`DuplicateError` naming both definitions, unless
    ``replace=True`` (a plug-in that means to override a built-in says so) or it is the same
    definition run again (a reloaded module). Every read (a lookup, ``in``, iteration, ``len``;
    the mapping methods go through these) first imports ``home``, once. Every table of quadnn is
    one of these.
    """

    def __init__(self, what: str, home: str | None = None) -> None:
        self.what, self.home = what, home
        self._entries: dict[str, Any] = {}

    def _load_home(self) -> None:
        """Import the module that registers the built-ins, once, before the first read."""
        if self.home is not None:
            home, self.home = self.home, None
            importlib.import_module(home)

    def __getitem__(self, name: str) -> Any:
        self._load_home()
        try:
            return self._entries[name]
        except KeyError:
            raise KeyError(f"unknown {self.what} {name!r}; known: {sorted(self._entries)}") from None

    def __iter__(self) -> Iterator[str]:
        self._load_home()
        return iter(self._entries)

    def __len__(self) -> int:
        self._load_home()
        return len(self._entries)

    def __setitem__(self, name: str, obj: Any) -> None:
        self.add(name, obj)

    def __delitem__(self, name: str) -> None:
        del self._entries[name]

    def add(self, name: str, obj: Any, replace: bool = False) -> Any:
        """Store ``obj`` under ``name``; see the class docstring for duplicates."""
        if name in self and not replace and not _same_definition(self[name], obj):
            raise DuplicateError(
                f"{self.what} {name!r} is already registered by {where(self[name])}; {where(obj)} registers it "
                "again: choose another name, or pass replace=True to override it"
            )
        self._entries[name] = obj
        return obj

    def register(self, name: str, replace: bool = False) -> Callable[[Any], Any]:
        """``@TABLE.register("name")`` stores the decorated class or function under ``name``."""

        def deco(obj: Any) -> Any:
            return self.add(name, obj, replace=replace)

        return deco


# the tables; each home registers the built-ins (values: what each table maps a name to)
CONTROLLERS = Registry("controller", "quadnn.controllers")  # builder(vehicle, controller params, networks)
ARCHITECTURES = Registry("network architecture", "quadnn.nn")  # class with .Params; (params, n_in, n_out)
ACTIVATIONS = Registry("activation", "quadnn.nn.activations")  # Activation class
FEATURES = Registry("network feature", "quadnn.nn.features")  # (n_in, fn)
TRAJECTORIES = Registry("trajectory", "quadnn.trajectory")  # builder(**keys) -> Trajectory
WIND_MODELS = Registry("wind kind", "quadnn.wind")  # WindModel subclass
SENSORS = Registry("sensor kind", "quadnn.sensors")  # Sensor class with .Params
ESTIMATORS = Registry("estimator", "quadnn.estimators")  # Estimator class with .Options
