"""The divergence monitor: which vehicles are still flying, and why the others stopped."""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from quadnn import layout
from quadnn.status import Status

_R33 = layout.OUTPUT_INDEX["R_33"]


def _finite(*arrays: np.ndarray) -> bool:
    """Every entry of ``arrays`` finite: their sum is (anything non-finite makes it so)."""
    total = 0.0
    for a in arrays:
        total += np.add.reduce(a, None)  # (the ufunc's reduction: no ndarray.sum Python layer)
    return math.isfinite(total)


class DivergenceMonitor:
    """Status, reason and end time per vehicle; a vehicle stops (``diverged``) when its state is
    non-finite, its position error exceeds ``max_position_error`` (m), it turns upside down
    (``R_33 < 0``: b3 points up), or the plant fails on it."""

    def __init__(self, B: int, max_position_error: float, duration: float) -> None:
        self.limit = max_position_error
        self.status = np.array([Status.OK.value] * B, dtype=object)
        self.reason = np.array([""] * B, dtype=object)
        self.t_end = np.full(B, float(duration))  # float even for an integer duration
        self.alive = np.ones(B, dtype=bool)

    def all_fine(
        self, out: np.ndarray, ex_norm: np.ndarray, vw: np.ndarray, xd: np.ndarray, command: np.ndarray
    ) -> bool:
        """Whether neither :meth:`check` nor :meth:`check_inputs` would stop a vehicle: their two
        fast tests, for the loop's common case (then it calls neither)."""
        return self._envelope_fine(out, ex_norm) and _finite(vw, xd, command)

    def _envelope_fine(self, out: np.ndarray, ex_norm: np.ndarray) -> bool:
        """No vehicle out of the envelope (a NaN fails every comparison): one reduction each, not
        the per-vehicle masks (the loop runs this every period)."""
        return bool(
            np.maximum.reduce(ex_norm) <= self.limit
            and np.minimum.reduce(out[:, _R33]) >= 0
            and _finite(out[:, layout.STATE])
        )

    def check(self, t: float, out: np.ndarray, ex_norm: np.ndarray) -> np.ndarray:
        """Stop the vehicles that left the envelope at ``t``; returns their indices."""
        if self._envelope_fine(out, ex_norm):
            return np.empty(0, dtype=int)
        state = out[:, layout.STATE]
        finite = np.isfinite(state).all(-1) & np.isfinite(ex_norm)
        limits = (
            (~finite, "non-finite state"),
            (ex_norm > self.limit, f"position error > {self.limit} m"),
            (out[:, _R33] < 0, "flipped over (R_33 < 0)"),
        )
        stopped = []
        for mask, why in limits:
            idx = np.flatnonzero(self.alive & mask)
            self.stop(idx, t, f"{why} at t={t:.3f} s")
            stopped += list(idx)
        return np.asarray(stopped, dtype=int)

    def check_inputs(self, t: float, vw: np.ndarray, xd: np.ndarray, command: np.ndarray) -> np.ndarray:
        """Stop, as ``failed``, the vehicles whose wind ``(B, 3)``, reference ``(B or 1, 5, 3)`` or
        command (a control block row, ``(B, n)``) is non-finite while their state is not: an error
        before the plant, not a divergence. Returns their indices."""
        if _finite(vw, xd, command):
            return np.empty(0, dtype=int)
        B = len(vw)
        ref_bad = ~np.isfinite(np.broadcast_to(xd, (B, *xd.shape[-2:]))).all((-1, -2))
        stopped = []
        for mask, what in (
            (~np.isfinite(vw).all(-1), "wind"),
            (ref_bad, "reference"),
            (~np.isfinite(command).all(-1), "command (f, M or rotor speeds)"),
        ):
            idx = np.flatnonzero(self.alive & mask)
            self.stop(idx, t, f"non-finite {what} at t={t:.3f} s", Status.FAILED)
            stopped += list(idx)
        return np.asarray(stopped, dtype=int)

    def stop(self, vehicles: Iterable[int], t: float, reason: str, status: Status = Status.DIVERGED) -> None:
        """Mark ``vehicles`` stopped at ``t`` with ``status`` (default diverged) and ``reason``."""
        for i in vehicles:
            self.status[i], self.reason[i], self.t_end[i], self.alive[i] = status.value, reason, t, False
