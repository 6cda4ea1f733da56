"""The divergence monitor: which vehicles are still flying, and why the others stopped."""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import NamedTuple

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


#: where a limit's value is read: the plant's outputs ``(B, n_outputs)`` or the control block ``(B, n_col)``
LIMIT_SOURCES = ("out", "block")


class Limit(NamedTuple):
    """One bound of the envelope: a vehicle stops (``diverged``, with ``reason``) when the value in
    ``column`` of ``source`` (one of ``LIMIT_SOURCES``) leaves ``[low, high]``."""

    source: str
    column: int
    low: float
    high: float
    reason: str


class DivergenceMonitor:
    """Status, reason and end time per vehicle; a vehicle stops (``diverged``) when its state is
    non-finite, its position error (the block's column ``ex_column``) exceeds ``max_position_error``
    (m), it turns upside down (``R_33 < 0``: b3 points up), or the plant fails on it.

    The envelope is :attr:`limits`, the one description of it: the fast test and the detailed
    check here and the C loop's fast test (quadnn/compiled/csrc/loop1.c, ``chunk_fine``, from
    :attr:`plan`) all read it, so a limit added there is enforced by both loops."""

    def __init__(self, B: int, max_position_error: float, duration: float, ex_column: int) -> None:
        self.limits = [
            Limit("block", ex_column, -math.inf, max_position_error, f"position error > {max_position_error} m"),
            Limit("out", _R33, 0.0, math.inf, "flipped over (R_33 < 0)"),
        ]
        self.status = np.array([Status.OK.value] * B, dtype=object)
        self.reason = np.array([""] * B, dtype=object)
        self.t_end = np.full(B, float(duration))  # float even for an integer duration
        self.alive = np.ones(B, dtype=bool)

    @property
    def plan(self) -> tuple[np.ndarray, np.ndarray]:
        """The limits for the C loop: ``(source code, column)`` rows (int64) and ``(low, high)`` rows."""
        at = np.array([(LIMIT_SOURCES.index(m.source), m.column) for m in self.limits], np.int64)
        return at.reshape(-1, 2), np.array([(m.low, m.high) for m in self.limits], float).reshape(-1, 2)

    def all_fine(self, out: np.ndarray, block: np.ndarray, vw: np.ndarray, xd: np.ndarray) -> bool:
        """Whether neither :meth:`check` nor :meth:`check_inputs` would stop a vehicle: their two
        fast tests, for the loop's common case (then it calls neither)."""
        return self._envelope_fine(out, block) and _finite(vw, xd, block)

    def _envelope_fine(self, out: np.ndarray, block: np.ndarray) -> bool:
        """No vehicle out of the envelope (a NaN fails every comparison): reductions, not the
        per-vehicle masks (the loop runs this every period)."""
        for m in self.limits:
            x = (out if m.source == "out" else block)[:, m.column]
            # a side at infinity needs no reduction, since a NaN fails the other; the low side is
            # tested when both are infinite (then it finds the NaN)
            if (m.low > -math.inf or m.high == math.inf) and not np.minimum.reduce(x) >= m.low:
                return False
            if m.high < math.inf and not np.maximum.reduce(x) <= m.high:
                return False
        return _finite(out[:, layout.STATE])

    def check(self, t: float, out: np.ndarray, block: np.ndarray) -> np.ndarray:
        """Stop the vehicles that left the envelope at ``t``; returns their indices."""
        if self._envelope_fine(out, block):
            return np.empty(0, dtype=int)
        src = {"out": out, "block": block}
        values = [src[m.source][:, m.column] for m in self.limits]
        finite = np.isfinite(out[:, layout.STATE]).all(-1)
        for x in values:
            finite &= np.isfinite(x)
        limits = [(~finite, "non-finite state")]
        limits += [((x < m.low) | (x > m.high), m.reason) for m, x in zip(self.limits, values, strict=True)]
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
