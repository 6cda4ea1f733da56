"""Allowed ranges of numeric config fields, declared on the field and checked by one function.

``m: float = num(4.34, gt=0)`` declares that ``m`` must be a finite number > 0; every
parameter dataclass calls :func:`check_fields` first in its ``validate``, so NaN, inf, a wrong
type or a value out of range fails with a :class:`ConfigError` naming the key and the range.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields
from typing import Any

from quadnn.registry import ACTIVATIONS, FEATURES


class ConfigError(ValueError):
    """An invalid configuration value; the message names the key and what is allowed."""


@dataclass(frozen=True)
class Range:
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None
    integer: bool = False
    length: int | None = None  # a tuple of this many numbers, each in the range
    min_length: int | None = None  # a list of at least this many numbers, each in the range
    why: str = ""  # what the bound protects (shown in the message)

    def text(self) -> str:
        parts = [f"> {self.gt:g}" if self.gt is not None else "", f">= {self.ge:g}" if self.ge is not None else ""]
        parts += [f"< {self.lt:g}" if self.lt is not None else "", f"<= {self.le:g}" if self.le is not None else ""]
        what = "an integer" if self.integer else "a finite number"
        bounds = " and ".join(p for p in parts if p)
        s = f"{what} {bounds}".strip()
        if self.length:
            s = f"{self.length} values, each {s}"
        elif self.min_length:
            s = f"a list of at least {self.min_length} values, each {s}"
        return f"must be {s}" + (f" ({self.why})" if self.why else "")

    def ok(self, v: Any) -> bool:
        if isinstance(v, bool) or not isinstance(v, int | float):
            return False
        if self.integer and not (isinstance(v, int) or (math.isfinite(v) and v == int(v))):
            return False
        if not math.isfinite(v):
            return False
        return not (
            (self.gt is not None and not v > self.gt)
            or (self.ge is not None and not v >= self.ge)
            or (self.lt is not None and not v < self.lt)
            or (self.le is not None and not v <= self.le)
        )


def num(default: Any = None, *, factory: Any = None, **bounds: Any) -> Any:
    """A dataclass field with ``default`` (or ``factory``) and its :class:`Range` (``gt``, ``ge``, ``lt``, ...)."""
    if factory is not None:
        return field(default_factory=factory, metadata={"range": Range(**bounds)})
    return field(default=default, metadata={"range": Range(**bounds)})


def check_value(value: Any, rng: Range, key: str) -> None:
    """Raise ConfigError naming ``key`` unless ``value`` is in ``rng``."""
    values = value if (rng.length or rng.min_length) else [value]
    if rng.length and (not isinstance(value, list | tuple) or len(value) != rng.length):
        raise ConfigError(f"{key} = {value!r}: {rng.text()}")
    if rng.min_length and (not isinstance(value, list | tuple) or len(value) < rng.min_length):
        raise ConfigError(f"{key} = {value!r}: {rng.text()}")
    if not all(rng.ok(v) for v in values):
        raise ConfigError(f"{key} = {value!r}: {rng.text()}")


def check_fields(obj: Any, prefix: str, skip_none: bool = False) -> None:
    """Check every field of dataclass ``obj`` that declares a range (``skip_none``: a field that is
    None, meaning "not given", passes)."""
    for f in fields(obj):
        rng = f.metadata.get("range")
        if rng is not None and not (skip_none and getattr(obj, f.name) is None):
            check_value(getattr(obj, f.name), rng, f"{prefix}.{f.name}")


def check_finite_tree(value: Any, key: str) -> None:
    """Every number inside ``value`` (nested lists/dicts, e.g. trajectory parameters) is finite."""
    if isinstance(value, bool):
        return
    if isinstance(value, int | float):
        if not math.isfinite(value):
            raise ConfigError(f"{key} = {value!r}: must be a finite number")
    elif isinstance(value, dict):
        for k, v in value.items():
            check_finite_tree(v, f"{key}.{k}")
    elif isinstance(value, list | tuple):
        for i, v in enumerate(value):
            check_finite_tree(v, f"{key}[{i}]")


def from_mapping(cls: type, spec: Any, prefix: str, base: Any = None, what: str = "", hint: str = "") -> Any:
    """Dataclass ``cls`` from an open config node ``spec`` (a mapping), over ``base`` (an instance of
    ``cls`` whose values fill the keys not given; None: ``cls``'s defaults), then validated.

    An unknown key fails naming the allowed ones (``what`` says whose keys they are, ``hint`` what
    to do instead); lists become tuples where the default is a tuple. Validated by its ``validate(prefix)``,
    or without one by :func:`check_fields`.
    """

    d = dict(spec)
    allowed = [f.name for f in fields(cls)]
    unknown = sorted(set(d) - set(allowed))
    if unknown:
        raise ConfigError(f"{prefix}.{unknown[0]}: not a key of {what or cls.__name__}; allowed {allowed}{hint}")
    defaults = asdict(base) if base is not None else {}
    tuples = {f.name for f in fields(cls) if isinstance(f.default, tuple)}
    d = {k: tuple(v) if k in tuples and isinstance(v, list | tuple) else v for k, v in d.items()}
    try:
        obj = cls(**{**defaults, **d})
    except TypeError as exc:
        raise ConfigError(f"{prefix}: {exc}") from None
    validate = getattr(obj, "validate", None)  # (a plain parameter dataclass: its fields' ranges)
    validate(prefix) if validate is not None else check_fields(obj, prefix)
    return obj


def check_names(obj: Any, prefix: str) -> None:
    """The registry names a network's parameters carry (``activation``, ``features``, where present)
    are registered, then every field is in range; ConfigError naming the key and the allowed names."""
    for key, table in (("activation", ACTIVATIONS), ("features", FEATURES)):
        value = getattr(obj, key, None)
        if value is not None and value not in table:
            raise ConfigError(f"{prefix}.{key} = {value!r}: allowed {sorted(table)}")
    check_fields(obj, prefix)
