"""The sensors of a flight: the ``sensors`` config group and the world side's measurement step.

:class:`SensorsConf` names what is on the vehicle: an IMU (:mod:`quadnn.sensors.imu`), a fix
(:mod:`quadnn.sensors.fix`) and plug-in sensors (``extra``: ``{kind: <registered name>, ...}``,
the kind's ``Params`` fields beside it). Null means absent; ``sensors=ideal`` has none, and the
flight computer then reads the true state (``estimator=truth``), as every flight did before
sensors existed.

:class:`Suite` holds the built sensors of a flight. Noise: sensor ``i`` of the vehicle with seed
``s`` draws from ``numpy.random.default_rng([s, STREAM, i])``, a stream of its own (the wind
draws from ``default_rng(s)``), so a vehicle measures the same in a batch as alone and adding a
sensor changes neither the wind nor the other sensors' noise.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from torch import Tensor

from quadnn.ranges import ConfigError, check_fields, from_mapping, num
from quadnn.sensors.fix import FixParams, FixSensor
from quadnn.sensors.imu import ImuAxis, ImuParams, ImuSensor
from quadnn.sensors.protocol import SENSORS, Sensor, Truth
from quadnn.tree import PyTree

#: the sensors' seed stream (``default_rng([seed, STREAM, i])``; the issue that brought them)
STREAM = 27
#: periods of noise drawn at once at least
AHEAD = 256


@dataclass(frozen=True)
class SensorsConf:
    """The ``sensors`` config group (``conf/sensors/``)."""

    imu: ImuParams | None = None  # null: no IMU
    fix: FixParams | None = None  # null: no position/velocity fix
    extra: list[Any] = field(default_factory=list)  # plug-in sensors as {kind: <SENSORS name>, <its Params' fields>}
    #: every noise of the IMU and the fix times this (densities, random walks, turn-on biases,
    #: sigmas; the estimator is tuned from the scaled values): the noise axis of issue 29's margins
    noise_scale: float = num(1.0, ge=0, le=1000)

    def build(self, control_rate: float, g: float = 9.81) -> list[Sensor]:
        """The sensors, validated (ConfigError naming the key): the IMU, the fix, then ``extra`` in order."""
        check_fields(self, "sensors", skip_none=True)
        out: list[Sensor] = []
        k = self.noise_scale
        if self.imu is not None:
            imu = replace(self.imu, gyro=_scaled(self.imu.gyro, k), accel=_scaled(self.imu.accel, k))
            out.append(ImuSensor(imu, control_rate, g, "sensors.imu"))
        if self.fix is not None:
            fix = replace(self.fix, **{f: k * getattr(self.fix, f) for f in ("position_sigma", "velocity_sigma",
                                                                             "heading_sigma")})  # fmt: skip
            out.append(FixSensor(fix, control_rate, g, "sensors.fix"))
        for i, spec in enumerate(self.extra):
            key = f"sensors.extra[{i}]"
            spec = dict(spec)
            kind = spec.pop("kind", None)
            if kind not in SENSORS:
                raise ConfigError(f"{key}.kind = {kind!r}: allowed {sorted(SENSORS)}")
            cls = SENSORS[kind]
            params = from_mapping(cls.Params, spec, key, what=f"the {kind!r} sensor")
            out.append(cls(params, control_rate, g, key))
        names = [s.name for s in out]
        if len(set(names)) != len(names):
            raise ConfigError(f"sensors: two sensors named alike {names}: each sensor's name must be unique")
        return out


def _scaled(axis: ImuAxis, k: float) -> ImuAxis:
    """``axis`` with its noise times ``k`` (its correlation time kept)."""
    return replace(axis, noise_density=k * axis.noise_density, random_walk=k * axis.random_walk,
                   turn_on_bias_sigma=k * axis.turn_on_bias_sigma)  # fmt: skip


class Suite:
    """The built sensors of one flight of ``len(seeds)`` vehicles.

    ``noise(n) (n, B, n_noise)``: the next ``n`` periods' noise of all sensors side by side, in
    period order however the loop asks (drawn ahead and kept, as :class:`quadnn.compiled.native_loop.WindAhead`
    keeps the wind); ``measure`` runs them all in the control period.
    """

    def __init__(self, sensors: Sequence[Sensor], seeds: Sequence[int]) -> None:
        self.sensors = list(sensors)
        for i, s in enumerate(self.sensors):
            s.start([np.random.default_rng([int(seed), STREAM, i]) for seed in seeds])
        self.B = len(seeds)
        self.n_noise = sum(s.n_noise for s in self.sensors)
        self.columns = tuple(c for s in self.sensors for c in s.columns)
        self.names = tuple(s.name for s in self.sensors)
        self._ahead = np.empty((0, self.B, self.n_noise))
        self._k = 0

    def __bool__(self) -> bool:
        return bool(self.sensors)

    def window(self, k0: int, n: int) -> np.ndarray:
        """Periods ``k0 .. k0 + n - 1``: ``(n, B, n_noise)`` contiguous; kept until :meth:`used`."""
        assert k0 == self._k, f"sensor noise drawn ahead from period {self._k}, asked for {k0}"
        have = len(self._ahead)
        if have < n:  # draw at least AHEAD periods at once (a period-by-period loop asks for one)
            m = max(n - have, AHEAD)
            fresh = [s.noise(m) for s in self.sensors] or [np.empty((m, self.B, 0))]
            self._ahead = np.ascontiguousarray(np.concatenate([self._ahead, np.concatenate(fresh, -1)]))
        return self._ahead[:n]

    def used(self, n: int) -> None:
        """The first ``n`` periods drawn ahead were flown."""
        self._k += n
        self._ahead = self._ahead[n:]

    def parameters(self) -> tuple[PyTree, ...]:
        return tuple(s.parameters() for s in self.sensors)

    def initial_state(self, batch: int) -> tuple[PyTree, ...]:
        return tuple(s.initial_state(batch) for s in self.sensors)


def measure_all(
    sensors: Sequence[Sensor], truth: Truth, noise: Tensor, state: tuple[PyTree, ...], p: tuple[PyTree, ...]
) -> tuple[dict[str, Tensor], tuple[PyTree, ...]]:
    """Every sensor's measurement by name ``{name: (B, len(columns))}`` and their next states;
    ``noise (B, n_noise)`` is split in the sensors' order."""
    z: dict[str, Tensor] = {}
    nxt = []
    i = 0
    for s, st, ps in zip(sensors, state, p, strict=True):
        z[s.name], ns = s.measure(truth, noise[:, i : i + s.n_noise], st, ps)
        nxt.append(ns)
        i += s.n_noise
    return z, tuple(nxt)
