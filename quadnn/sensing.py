"""The seam between the world and the flight computer: sensors, estimator and compute delay of a flight.

The world (plant, wind, :mod:`quadnn.sensors`) produces measurements; the flight computer
(:mod:`quadnn.estimators`, the controller, the allocation) turns them into rotor commands, which
reach the rotors ``sim.compute_delay`` s later. :class:`SensingSpec` is the validated description
a :class:`~quadnn.config.Run` carries; :meth:`SensingSpec.start` builds a flight's
:class:`Sensing` (sensors seeded per vehicle, the estimator, the command queue).

``sensors=ideal estimator=truth`` with no delay is :data:`IDEAL`: the control period then reads
the plant's true state exactly as before sensors existed (the same graph, bit for bit).

Compute delay ``d = q dt + r`` (``dt`` the control period, ``0 <= r < dt`` a multiple of the
plant step ``sim.dt_internal``): the command computed in period ``k`` acts from ``t_k + d``. The
period keeps the last commands in its state (``q`` of them, ``q + 1`` when ``r > 0``) and returns
what the rotors get over ``[t_k, t_k + r)`` and ``[t_k + r, t_{k+1})``; before the first command
arrives the rotors hold the hover command the plant starts with.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from torch import Tensor

from quadnn.estimators import EstimatorConf
from quadnn.estimators.protocol import Estimator
from quadnn.ranges import ConfigError
from quadnn.sensors.protocol import Sensor
from quadnn.sensors.suite import SensorsConf, Suite


@dataclass(frozen=True)
class SensingSpec:
    """Sensors, estimator and compute delay, validated (:meth:`check`)."""

    sensors: SensorsConf = field(default_factory=SensorsConf)
    estimator: EstimatorConf = field(default_factory=EstimatorConf)
    compute_delay: float = 0.0  # s
    rate: float = 500.0  # Hz, the control rate
    dt_internal: float = 0.002  # s, the plant step
    g: float = 9.81
    #: the controller reads the estimate's acceleration (controller.acceleration = accelerometer)
    accelerometer: bool = False

    @property
    def ideal(self) -> bool:
        return (
            not self.sensors.imu
            and not self.sensors.fix
            and not self.sensors.extra
            and (self.estimator.name == "truth" and self.compute_delay == 0 and not self.accelerometer)
        )

    def plant_step(self) -> float:
        """s, the plant's internal step: the control period in ``ceil(dt / sim.dt_internal)`` equal parts."""
        dt = 1.0 / self.rate
        return dt / max(1, math.ceil(dt / self.dt_internal - 1e-9))

    def delay(self) -> tuple[int, int]:
        """``(q, j)``: the compute delay as ``q`` control periods plus ``j`` plant steps (less than a period)."""
        h, d = self.plant_step(), self.compute_delay
        if not 0 <= d <= 1.0:
            raise ConfigError(f"sim.compute_delay = {d!r}: must be in [0, 1] s")
        steps = d / h
        if abs(steps - round(steps)) > 1e-6:
            raise ConfigError(
                f"sim.compute_delay = {d:g} s: must be a multiple of the plant step {h:g} s (1/sim.rate in "
                f"ceil(1/(sim.rate sim.dt_internal)) parts)"
            )
        per_period = int(round(1.0 / (self.rate * h)))
        return int(round(steps)) // per_period, int(round(steps)) % per_period

    def check(self) -> None:
        """Every part built once (ConfigError naming the key), before anything flies."""
        self.delay()
        self.start([0])

    def start(self, seeds: Sequence[int], hover: Tensor | float = 0.0) -> Sensing:
        sensors = self.sensors.build(self.rate, self.g)
        estimator = self.estimator.build(sensors, 1.0 / self.rate, self.g)
        q, j = self.delay()
        return Sensing(Suite(sensors, seeds), estimator, q, j * self.plant_step(), hover)


IDEAL = SensingSpec()


class Sensing:
    """A flight's sensors (seeded), estimator and command queue: ``q`` whole periods of delay and
    ``split`` s more (the plant step of a period is then flown in two parts); ``hover`` rad/s, the
    rotor speeds before the first command arrives (``(B, 4)`` or a number)."""

    def __init__(self, suite: Suite, estimator: Estimator, q: int, split: float, hover: Tensor | float) -> None:
        self.suite, self.estimator, self.q, self.split, self.hover = suite, estimator, q, split, hover
        self.hold = q + (1 if split > 0 else 0)  # commands kept in the period's state

    @property
    def sensors(self) -> list[Sensor]:
        return self.suite.sensors
