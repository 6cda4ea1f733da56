"""The divergence monitor: which vehicles are still flying, and why the others stopped."""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from quadnn import layout
from quadnn.status import Status


class DivergenceMonitor:
    """Status, reason and end time per vehicle; a vehicle stops (``diverged``) when its state is
    non-finite, its position error exceeds ``max_position_error`` (m), it turns upside down
    (``R_33 < 0``: b3 points up), or the plant fails on it."""

    def __init__(self, B: int, max_position_error: float, duration: float) -> None:
        self.limit = max_position_error
        self.status = np.array([Status.OK.value] * B, dtype=object)
        self.reason = np.array([""] * B, dtype=object)
        self.t_end = np.full(B, duration)
        self.alive = np.ones(B, dtype=bool)

    def check(self, t: float, out: np.ndarray, ex_norm: np.ndarray) -> np.ndarray:
        """Stop the vehicles that left the envelope at ``t``; returns their indices."""
        state = out[:, layout.STATE]
        # fast test first (a NaN fails every comparison), the per-vehicle masks only when it fails
        if ex_norm.max() <= self.limit and layout.column(out, "R_33").min() >= 0 and math.isfinite(state.sum()):
            return np.empty(0, dtype=int)
        finite = np.isfinite(state).all(-1) & np.isfinite(ex_norm)
        limits = (
            (~finite, "non-finite state"),
            (ex_norm > self.limit, f"position error > {self.limit} m"),
            (layout.column(out, "R_33") < 0, "flipped over (R_33 < 0)"),
        )
        stopped = []
        for mask, why in limits:
            idx = np.flatnonzero(self.alive & mask)
            self.stop(idx, t, f"{why} at t={t:.3f} s")
            stopped += list(idx)
        return np.asarray(stopped, dtype=int)

    def stop(self, vehicles: Iterable[int], t: float, reason: str) -> None:
        """Mark ``vehicles`` diverged at ``t`` with ``reason``."""
        for i in vehicles:
            self.status[i], self.reason[i], self.t_end[i], self.alive[i] = Status.DIVERGED.value, reason, t, False
