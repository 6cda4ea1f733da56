"""Name -> plug-in tables: activations, network features, controllers, trajectories, wind models."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any


class Registry(dict):
    """A ``dict`` filled by the :meth:`register` decorator; a missing name fails listing the known ones."""

    def __init__(self, what: str) -> None:
        super().__init__()
        self.what = what

    def register(self, name: str) -> Callable[[Any], Any]:
        """``@TABLE.register("name")`` stores the decorated class or function under ``name``."""

        def deco(obj: Any) -> Any:
            self[name] = obj
            return obj

        return deco

    def __missing__(self, name: str) -> Any:
        raise KeyError(f"unknown {self.what} {name!r}; known: {sorted(self)}")
