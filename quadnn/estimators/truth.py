"""The ``truth`` estimator: the flight computer reads the plant's true state (the ideal world)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import torch
from torch import Tensor

from quadnn.estimators.protocol import ESTIMATORS, Estimate
from quadnn.sensors.protocol import Sensor, Truth
from quadnn.tree import PyTree


@dataclass(frozen=True)
class TruthOptions:
    pass


class _Empty(NamedTuple):
    pass


@ESTIMATORS.register("truth")
class TruthEstimator:
    """Passes the truth through: with ``sensors=ideal`` every flight is what it was before sensors."""

    Options = TruthOptions
    name = "truth"
    covariance = False  # whether Estimate.P holds the error covariance (the nees column)
    needs: tuple[str, ...] = ()

    def __init__(self, options: TruthOptions, sensors: Sequence[Sensor], dt: float, g: float = 9.81) -> None:
        pass

    def parameters(self) -> _Empty:
        return _Empty()

    def initial_state(self, batch: int) -> _Empty:
        return _Empty()

    def estimate(self, z: dict[str, Tensor], truth: Truth, state: PyTree, p: PyTree) -> tuple[Estimate, _Empty]:
        zero = torch.zeros_like(truth.x)
        return Estimate(
            truth.x, truth.v, truth.R, truth.Omega, truth.a, zero, zero, truth.x.new_zeros(truth.x.shape[0], 0, 0)
        ), state
