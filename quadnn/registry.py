"""Name -> plug-in tables: activations, network features, controllers, trajectories, wind models."""

from __future__ import annotations

import inspect
from collections.abc import Callable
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


class Registry(dict):
    """A ``dict`` filled by the :meth:`register` decorator; a missing name fails listing the known ones.

    Registering a name that is taken raises :class:`DuplicateError` naming both definitions, unless
    ``replace=True`` (a plug-in that means to override a built-in says so) or it is the same
    definition run again (a reloaded module). Every table of quadnn is one of these.
    """

    def __init__(self, what: str) -> None:
        super().__init__()
        self.what = what

    def add(self, name: str, obj: Any, replace: bool = False) -> Any:
        """Store ``obj`` under ``name``; see the class docstring for duplicates."""
        if name in self and not replace and not _same_definition(self[name], obj):
            raise DuplicateError(
                f"{self.what} {name!r} is already registered by {where(self[name])}; {where(obj)} registers it "
                "again: choose another name, or pass replace=True to override it"
            )
        super().__setitem__(name, obj)
        return obj

    def __setitem__(self, name: str, obj: Any) -> None:
        self.add(name, obj)

    def update(self, *args: Any, **kwargs: Any) -> None:
        for k, v in dict(*args, **kwargs).items():
            self.add(k, v)

    def register(self, name: str, replace: bool = False) -> Callable[[Any], Any]:
        """``@TABLE.register("name")`` stores the decorated class or function under ``name``."""

        def deco(obj: Any) -> Any:
            return self.add(name, obj, replace=replace)

        return deco

    def __missing__(self, name: str) -> Any:
        raise KeyError(f"unknown {self.what} {name!r}; known: {sorted(self)}")
