"""What a sensor is to the world side of the loop: the :class:`Sensor` protocol and its inputs.

A sensor turns the plant's true state into a measurement, one row per vehicle and control period.
Its randomness is state-independent (white noise, bias processes, dropouts, sample instants), so
it is drawn ahead in windows in numpy from each vehicle's own generator (:meth:`Sensor.noise`),
the way the wind is; what depends on the state (the truth, sample-and-hold, latency buffers) runs
in torch inside the control period (:meth:`Sensor.measure`), so that it compiles with it and flies
on the native loop. :data:`SENSORS` holds the kinds by name (plug-ins register there).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np
from torch import Tensor

from quadnn.ranges import ConfigError

#: sensor kind -> class ``(params, control_rate, g) -> Sensor`` with a ``Params`` dataclass
from quadnn.registry import SENSORS as SENSORS
from quadnn.tree import PyTree


class Truth(NamedTuple):
    """The plant's true state at ``t_k`` as sensors read it (batch ``B``)."""

    x: Tensor  # (B, 3) m, inertial (e3 down)
    v: Tensor  # (B, 3) m/s
    R: Tensor  # (B, 3, 3) body to inertial
    Omega: Tensor  # (B, 3) rad/s, body
    a: Tensor  # (B, 3) m/s^2, der(v): the FMU's acceleration of the centre of mass, inertial
    dOmega: Tensor  # (B, 3) rad/s^2, der(Omega)


@runtime_checkable
class Sensor(Protocol):
    """One sensor on ``B`` vehicles.

    ``columns``: names of its measurement's columns (prefixed by ``name`` in logs). ``n_noise``:
    columns of its noise row per period. ``noise(n)``: the next ``n`` periods' rows ``(n, B,
    n_noise)``, drawn from the generators of :meth:`start` (one per vehicle: a vehicle measures
    the same in a batch as alone). ``measure(truth, noise, state, k_fresh)`` is pure batched
    torch (no Python branches on values): ``noise (B, n_noise)`` -> ``z (B, len(columns))`` and
    the next state. ``parameters()`` and ``initial_state(B)`` are pytrees of tensors.
    """

    name: str
    columns: tuple[str, ...]
    n_noise: int
    rate: float  # Hz, its sample rate (divides the control rate)

    def start(self, rngs: Sequence[np.random.Generator]) -> None: ...

    def noise(self, n: int) -> np.ndarray: ...

    def parameters(self) -> PyTree: ...

    def initial_state(self, batch: int) -> PyTree: ...

    def measure(self, truth: Truth, noise: Tensor, state: PyTree, p: PyTree) -> tuple[Tensor, PyTree]: ...


def sample_periods(rate: float, control_rate: float, key: str) -> int:
    """Control periods per sample of a sensor at ``rate`` Hz: a whole number >= 1, else ConfigError."""
    if not rate > 0:
        raise ConfigError(f"{key} = {rate!r}: must be > 0 Hz")
    if rate > control_rate * (1 + 1e-9):
        raise ConfigError(f"{key} = {rate:g} Hz: exceeds the control rate sim.rate = {control_rate:g} Hz")
    n = control_rate / rate
    if abs(n - round(n)) > 1e-9 * n:
        raise ConfigError(
            f"{key} = {rate:g} Hz: must divide the control rate sim.rate = {control_rate:g} Hz "
            f"(a whole number of periods per sample; {n:.4g} here)"
        )
    return int(round(n))


def periods_of(seconds: float, control_rate: float, key: str) -> int:
    """``seconds`` as a whole number of control periods, else ConfigError naming ``key``."""
    if not seconds >= 0:
        raise ConfigError(f"{key} = {seconds!r}: must be >= 0 s")
    n = seconds * control_rate
    if abs(n - round(n)) > 1e-6:
        raise ConfigError(
            f"{key} = {seconds:g} s: must be a multiple of the control period 1/sim.rate = {1 / control_rate:g} s"
        )
    return int(round(n))
