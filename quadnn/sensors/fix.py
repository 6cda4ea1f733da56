"""Position and velocity fixes with a heading reference: motion capture indoors, GNSS outdoors.

A fix samples the true position ``x``, velocity ``v`` and the heading vector ``h = R^T e1`` (the
inertial e1 axis seen in the body: what a motion-capture marker frame or a magnetometer gives;
it makes yaw observable) every ``1 / rate`` s; it reaches the flight computer ``latency`` s later,
unless it is dropped (probability ``dropout`` per sample). Between arrivals the last one is held.
Noise: white, Gaussian, ``position_sigma`` m and ``velocity_sigma`` m/s per axis, and a rotation of
``heading_sigma`` rad per axis about the body axes (``h + n x h``, first order). The measurement
carries ``fresh``: 1 in the period a fix arrives, so an estimator corrects once per fix.

Defaults are zero noise at the control rate without latency; the presets (``conf/sensors/``)
give sourced values.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import torch
from torch import Tensor

from quadnn.ranges import check_fields, num
from quadnn.sensors.protocol import SENSORS, Truth, periods_of, sample_periods


@dataclass  # (not frozen: Hydra merges a preset into a null node of this type field by field)
class FixParams:
    """A position/velocity/heading fix (units per field)."""

    rate: float = num(500.0, gt=0)  # Hz, sample rate (divides the control rate)
    latency: float = num(0.0, ge=0, le=2.0)  # s, from sampling to arrival (a multiple of the control period)
    position_sigma: float = num(0.0, ge=0, le=100.0)  # m, per axis
    velocity_sigma: float = num(0.0, ge=0, le=100.0)  # m/s, per axis
    heading_sigma: float = num(0.0, ge=0, le=1.0)  # rad, per body axis
    dropout: float = num(0.0, ge=0, lt=1)  # probability that a sample never arrives


class FixState(NamedTuple):
    history: Tensor  # (B, L, 9): the truth [x, v, h] of the last L periods, oldest first (L = latency periods)
    held: Tensor  # (B, 10): the last fix that arrived, and its fresh flag


class _NoParams(NamedTuple):
    pass


@SENSORS.register("fix")
class FixSensor:
    """The fix as a sensor of the loop: columns ``fix_x_1..3`` (m), ``fix_v_1..3`` (m/s), ``fix_h_1..3``
    and ``fix_fresh``. Noise row per period: position, velocity, heading noise (3 each), then 1
    where a fix arrives (10 columns)."""

    Params = FixParams
    name = "fix"
    columns: tuple[str, ...] = (*(f"fix_{q}_{i}" for q in "xvh" for i in "123"), "fix_fresh")
    n_noise = 10

    def __init__(self, params: FixParams, control_rate: float, g: float = 9.81, key: str = "sensors.fix") -> None:
        check_fields(params, key)
        self.params, self.rate, self.key = params, params.rate, key
        self.every = sample_periods(params.rate, control_rate, f"{key}.rate")
        self.delay = periods_of(params.latency, control_rate, f"{key}.latency")  # periods
        self._k = 0

    def start(self, rngs: Sequence[np.random.Generator]) -> None:
        self.rngs, self._k = list(rngs), 0

    def noise(self, n: int) -> np.ndarray:
        """Per vehicle and period nine normal draws and one uniform (dropout), whether or not a fix is
        sampled then, so the stream does not depend on the rate."""
        p = self.params
        scale = np.repeat([p.position_sigma, p.velocity_sigma, p.heading_sigma], 3)
        w = np.stack([g.standard_normal((n, 9)) for g in self.rngs], axis=1) * scale  # (n, B, 9)
        kept = np.stack([g.random(n) for g in self.rngs], axis=1) >= p.dropout  # (n, B)
        k = self._k + np.arange(n)
        sampled = k - self.delay  # the period each arrival was sampled in
        arrives = (sampled >= 0) & (sampled % self.every == 0)
        self._k += n
        return np.concatenate([w, (arrives[:, None] & kept)[..., None].astype(float)], -1)

    def parameters(self) -> _NoParams:
        return _NoParams()

    def initial_state(self, batch: int) -> FixState:
        return FixState(
            torch.zeros(batch, self.delay, 9, dtype=torch.float64), torch.zeros(batch, 10, dtype=torch.float64)
        )

    def measure(self, truth: Truth, noise: Tensor, state: FixState, p: _NoParams) -> tuple[Tensor, FixState]:
        now = torch.cat([truth.x, truth.v, truth.R[..., 0, :]], -1)  # h = R^T e1: the first row of R
        if self.delay:  # (structure, not a value: fixed per flight)
            past, history = state.history[:, 0], torch.cat([state.history[:, 1:], now[:, None]], 1)
        else:
            past, history = now, state.history
        h = past[:, 6:9]
        z = torch.cat([past[:, :6] + noise[:, :6], h + torch.linalg.cross(noise[:, 6:9], h), noise[:, 9:10]], -1)
        fresh = noise[:, 9:10] > 0
        held = torch.where(fresh, z, torch.cat([state.held[:, :9], torch.zeros_like(noise[:, 9:10])], -1))
        return held, FixState(history, held)
