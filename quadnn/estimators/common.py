"""Pieces the filters share: reading their sensors, starting on the truth, the fix's latency."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import torch
from torch import Tensor

from quadnn.ranges import ConfigError
from quadnn.sensors.fix import FixSensor
from quadnn.sensors.imu import ImuSensor
from quadnn.sensors.protocol import Sensor

#: the floor under a measurement variance (m^2, (m/s)^2, rad^2): noise-free fixes keep the
#: innovation covariance invertible
VAR_FLOOR = 1e-12


def imu_and_fix(name: str, sensors: Sequence[Sensor]) -> tuple[ImuSensor, FixSensor]:
    """The IMU and the fix an estimator reads; ConfigError naming ``estimator.name`` without them."""
    by = {s.name: s for s in sensors}
    missing = [n for n in ("imu", "fix") if n not in by]
    if missing:
        raise ConfigError(
            f"estimator.name = {name!r} needs the sensors {missing} (sensors.{missing[0]} is null; "
            f"the config has {sorted(by) or 'none'}): choose sensors=indoor or outdoor, or estimator=truth"
        )
    imu, fix = by["imu"], by["fix"]
    if not isinstance(imu, ImuSensor) or not isinstance(fix, FixSensor):
        raise ConfigError(f"estimator.name = {name!r}: sensors 'imu' and 'fix' must be the built-in kinds")
    return imu, fix


def started(flag: Tensor, estimate: Tensor, truth: Tensor) -> Tensor:
    """``estimate`` where the filter has started (``flag (B, 1)`` > 0), else the truth (period 0)."""
    f = flag.reshape(flag.shape[0], *([1] * (estimate.dim() - 1)))
    return torch.where(f > 0, estimate, truth)


def where_fresh(fresh: Tensor, new: Any, old: Any) -> Any:
    """``new`` where a fix arrived (``fresh (B, 1)``), else ``old``, for a tensor of any rank."""
    f = fresh.reshape(fresh.shape[0], *([1] * (new.dim() - 1)))
    return torch.where(f > 0, new, old)


def push(history: Tensor, now: Tensor) -> Tensor:
    """The last ``L`` periods' values ``(B, L, n)``, oldest first, with ``now (B, n)`` appended."""
    if history.shape[1] == 0:
        return history
    return torch.cat([history[:, 1:], now[:, None]], 1)


def delayed(history: Tensor, now: Tensor) -> Tensor:
    """The value ``L`` periods ago (the oldest in ``history``), or ``now`` without latency."""
    return history[:, 0] if history.shape[1] else now
