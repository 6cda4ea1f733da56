"""Timed events: tunable plant parameters set between control periods (docs/model.md section 9).

``events: [{t: 10, set: {eta_3: 0.7}}, {t: 15, set: {m: 5.2, J_33: 0.16}}]`` damages a propeller
at 10 s and picks up a payload at 15 s. An event at ``t`` acts from the first period that starts
at or after ``t`` (period ``k = ceil(t * rate)``; an event between two periods is moved to the
next one, and the summary records the time it took effect), on every vehicle still flying, in
the Python and the native loop alike (through :meth:`quadnn.plant.BatchPlant.set`, the FMI set
function). The controller is not told: it keeps its own model of the vehicle.

Validated before flight: known tunable names (the FMU's, generated into
:data:`quadnn._layout_names.TUNABLE` with their ranges), values in range, ``omega_min <=
omega_max`` after every event, times inside the flight.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from quadnn._layout_names import TUNABLE
from quadnn.ranges import ConfigError

__all__ = ["Event", "EventSchedule", "TUNABLE", "schedule"]


@dataclass(frozen=True)
class Event:
    """One timed change of the plant: at ``t`` (s) set each tunable parameter of ``set`` (FMU name ->
    value in the FMU's unit)."""

    t: float = 0.0
    set: dict[str, float] = field(default_factory=dict)


def _check_value(key: str, name: str, value: object) -> float:
    if name not in TUNABLE:
        raise ConfigError(f"{key}.{name}: not a tunable plant parameter; allowed: {sorted(TUNABLE)}")
    lo, hi, positive = TUNABLE[name]
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"{key}.{name} = {value!r}: must be a finite number")
    if value < lo or value > hi or (positive and not value > 0):
        bounds = "> 0" if positive else f"in [{lo:g}, {hi:g}]"
        raise ConfigError(f"{key}.{name} = {value!r}: must be {bounds}")
    return float(value)


@dataclass(frozen=True)
class EventSchedule:
    """Validated events on the period grid: ``periods[i]`` is the period from which ``values[i]`` act."""

    periods: tuple[int, ...] = ()
    values: tuple[dict[str, float], ...] = ()
    rate: float = 1.0

    def __bool__(self) -> bool:
        return bool(self.periods)

    def at(self, k: int) -> dict[str, float]:
        """The parameters set from period ``k`` (empty when no event starts there)."""
        out: dict[str, float] = {}
        for p, v in zip(self.periods, self.values, strict=True):
            if p == k:
                out.update(v)
        return out

    def next_from(self, k: int) -> int | None:
        """The first period ``>= k`` where an event acts, or None."""
        return next((p for p in self.periods if p >= k), None)

    def names(self) -> list[str]:
        """Every parameter some event sets, in first-appearance order."""
        return list(dict.fromkeys(n for v in self.values for n in v))

    def columns(self, t: np.ndarray, initial: Mapping[str, float]) -> dict[str, np.ndarray]:
        """``plant_<name>``: the value in force over the period starting at each time ``t`` (s) of a
        time series, for every name an event sets (``initial``: the values before any event)."""
        k = np.rint(np.asarray(t, float) * self.rate).astype(np.int64)
        out = {}
        for name in self.names():
            col = np.full(k.shape, float(initial[name]))
            for p, v in zip(self.periods, self.values, strict=True):
                if name in v:
                    col[k >= p] = v[name]
            out[f"plant_{name}"] = col
        return out

    def describe(self) -> str:
        """The events as they took effect, JSON: ``[{"t": s, "set": {...}}, ...]`` (the summary's)."""
        return json.dumps([{"t": p / self.rate, "set": v} for p, v in zip(self.periods, self.values, strict=True)],
                          sort_keys=True)  # fmt: skip


def schedule(events: Sequence[object], duration: float, rate: float, initial: Mapping[str, float]) -> EventSchedule:
    """Validate ``events`` (:class:`Event` or mappings with ``t`` and ``set``) for a flight of
    ``duration`` s at ``rate`` Hz whose plant starts with the parameter values ``initial``;
    ConfigError naming ``events[i]...`` otherwise. Events are applied in time order (at the same
    time, in list order)."""
    rows = []
    for i, ev in enumerate(events):
        key = f"events[{i}]"
        t = ev.t if isinstance(ev, Event) else (ev or {}).get("t") if isinstance(ev, Mapping) else None
        values = ev.set if isinstance(ev, Event) else ev.get("set") if isinstance(ev, Mapping) else None
        if isinstance(ev, Mapping) and set(ev) - {"t", "set"}:
            raise ConfigError(f"{key}: unknown keys {sorted(set(ev) - {'t', 'set'})}; allowed: ['set', 't']")
        if isinstance(t, bool) or not isinstance(t, int | float) or not math.isfinite(t):
            raise ConfigError(f"{key}.t = {t!r}: must be a finite time in s")
        if not 0 <= t < duration:
            raise ConfigError(f"{key}.t = {t!r}: must be inside the flight, 0 <= t < sim.duration = {duration:g} s")
        if not isinstance(values, Mapping) or not values:
            raise ConfigError(f"{key}.set = {values!r}: must map tunable parameters to values, e.g. {{eta_3: 0.7}}")
        checked = {str(n): _check_value(f"{key}.set", str(n), v) for n, v in values.items()}
        rows.append((math.ceil(t * rate - 1e-9), i, checked))
    rows.sort(key=lambda r: (r[0], r[1]))
    state = {n: float(initial.get(n, 0.0)) for n in TUNABLE}
    for _, i, values in rows:
        state.update(values)
        if not state["omega_min"] <= state["omega_max"]:
            raise ConfigError(f"events[{i}].set: leaves omega_min = {state['omega_min']:g} above omega_max = "
                              f"{state['omega_max']:g}")  # fmt: skip
    return EventSchedule(tuple(r[0] for r in rows), tuple(r[2] for r in rows), rate)
