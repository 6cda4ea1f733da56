"""The flight computer's estimators (the ``estimator`` config group): ``truth``, ``complementary``, ``ekf``.

:class:`EstimatorConf` names one from :data:`ESTIMATORS` with its options; :meth:`EstimatorConf.build`
checks the options against the estimator's ``Options`` dataclass and that the sensors it needs are
configured (ConfigError naming the key, before flight).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from quadnn.estimators import complementary, ekf, truth
from quadnn.estimators.protocol import ESTIMATORS, Estimate, Estimator
from quadnn.ranges import ConfigError, from_mapping
from quadnn.sensors.protocol import Sensor


@dataclass(frozen=True)
class EstimatorConf:
    """The ``estimator`` config group (``conf/estimator/``)."""

    name: str = "truth"  # a name in ESTIMATORS: truth | complementary | ekf (or a plug-in's)
    options: dict[str, Any] = field(default_factory=dict)  # the estimator's Options fields

    def build(self, sensors: Sequence[Sensor], dt: float, g: float = 9.81) -> Estimator:
        if self.name not in ESTIMATORS:
            raise ConfigError(f"estimator.name = {self.name!r}: allowed {sorted(ESTIMATORS)}")
        cls = ESTIMATORS[self.name]
        options = from_mapping(cls.Options, self.options, "estimator.options", what=f"the {self.name!r} estimator")
        have = {s.name for s in sensors}
        missing = [n for n in cls.needs if n not in have]
        if missing:
            raise ConfigError(
                f"estimator.name = {self.name!r} needs the sensors {missing}, which the config lacks "
                f"(sensors has {sorted(have) or 'none'}): set sensors.{missing[0]}, or choose sensing=indoor|outdoor"
            )
        return cls(options, sensors, dt, g)


__all__ = ["ESTIMATORS", "Estimate", "Estimator", "EstimatorConf", "complementary", "ekf", "truth"]
