"""What a flight keeps: the time series (one row per logged step) and the online metrics.

Rows of the time series at time ``t_k`` hold the state at ``t_k``, the control computed from it,
and the plant's diagnostics (true ``Delta_1``, ``Delta_2``) evaluated at ``t_k`` with the rotor
speeds held over the previous period. Columns are named from :mod:`quadnn.layout` (the plant)
and from the control period's block (the controller, its approximators' weight norms included).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from quadnn import layout
from quadnn.period import METRIC_COLUMNS

V3 = ("1", "2", "3")
#: where a log row's segments come from (Recorder.plan; the codes of loop1.c's record)
ROW_SOURCES = ("t", "out", "xd", "block", "vw")


class Recorder:
    """The log of ``B`` vehicles and their online metrics.

    ``block_columns``: the control period's columns (:func:`quadnn.period.block_columns`); all
    but the metric-only ones are logged. ``log_every = 0`` keeps no time series.
    """

    def __init__(self, B: int, n_steps: int, block_columns: Sequence[str], log_every: int, k_transient: int) -> None:
        self.block_columns = list(block_columns)
        logged = [c for c in self.block_columns if c not in METRIC_COLUMNS]
        self.n_block = len(logged)
        assert self.block_columns[: self.n_block] == logged, "metric-only columns come last"
        segments = self.segments(logged)
        self.columns: list[str] = [c for _, cols, _, _ in segments for c in cols]
        self.seg: dict[str, slice] = {}
        # the plan, as slices for record() (every period): (source code, source columns, log columns)
        self._copies: list[tuple[int, slice, slice]] = []
        i = 0
        for name, cols, source, first in segments:
            self.seg[name] = slice(i, i + len(cols))
            self._copies.append((ROW_SOURCES.index(source), slice(first, first + len(cols)), self.seg[name]))
            i += len(cols)
        #: the same for the C loop: rows ``(source code, first source column, first log column, columns)``
        self.plan = np.array([(q, r.start, c.start, c.stop - c.start) for q, r, c in self._copies], np.int64)
        self.col = {c: j for j, c in enumerate(self.block_columns)}
        self.norm_columns = [c for c in self.block_columns if c.startswith("norm_")]
        self.final_norms = np.zeros((B, len(self.norm_columns)))
        self._norm_idx = [self.col[c] for c in self.norm_columns]
        self.log_every = log_every
        self.n_log = (n_steps + log_every - 1) // log_every + 1 if log_every else 0
        self.log = np.full((self.n_log, B, len(self.columns)), np.nan) if self.n_log else None
        self._row = np.zeros((B, len(self.columns)))
        self.metrics = OnlineMetrics(B, k_transient, [self.col[c] for c in OnlineMetrics.COLUMNS])
        self.last_k = 0

    @staticmethod
    def segments(logged: list[str]) -> list[tuple[str, list[str], str, int]]:
        """Each segment of a log row: its name, its columns, where they come from (one of
        ``ROW_SOURCES``) and the source's first column read; ``logged``, the block's logged columns.
        The one description of the row: :meth:`record` and the C loop (quadnn/compiled/csrc/loop1.c,
        ``record``) both copy by the plan made from it, so a segment added here is logged by both."""
        return [
            ("t", ["t"], "t", 0),
            ("state", list(layout.STATES), "out", layout.STATE.start),
            ("reference", [f"xd_{i}" for i in V3] + [f"vd_{i}" for i in V3], "xd", 0),  # the jet's rows 0, 1
            ("block", logged, "block", 0),
            ("vw", [f"vw_{i}" for i in V3], "vw", 0),
            ("Delta1", [f"Delta1_{i}" for i in V3], "out", layout.OUT["Delta1"].start),
            ("Delta2", [f"Delta2_{i}" for i in V3], "out", layout.OUT["Delta2"].start),
        ]

    def record(self, k: int, t: float, out: np.ndarray, xd: np.ndarray, block: np.ndarray, vw: np.ndarray,
               logged: np.ndarray) -> None:  # fmt: skip
        """Log step ``k`` for the vehicles in ``logged`` (straight into the log when all are): the
        row plan on the plant's outputs ``out (B, n_outputs)``, the reference jet ``xd (B or 1, 5,
        3)``, the ``block (B, n_col)`` and the wind ``vw (B, 3)``."""
        self.last_k = k
        if self.log is None or k % self.log_every:
            return
        last = self.log[k // self.log_every]
        dst = last if logged.all() else self._row
        sources = (t, out, xd.reshape(-1, 15), block, vw)
        for src, read, cols in self._copies:
            dst[:, cols] = sources[src] if src == 0 else sources[src][:, read]  # type: ignore[index]
        if dst is self._row:
            last[logged] = self._row[logged]

    def freeze(self, vehicles: np.ndarray | Sequence[int], block: np.ndarray) -> None:
        """Keep the weight norms of ``vehicles`` as they are in ``block`` (their final values)."""
        for i in vehicles:
            self.final_norms[i] = block[i, self._norm_idx]

    def timeseries(self, B: int) -> pd.DataFrame | None:
        """Long format: one row per (vehicle, logged step), ``vehicle`` first."""
        if self.log is None:
            return None
        n_rows = min(self.n_log, self.last_k // self.log_every + 1)
        arr = self.log[:n_rows]
        ts = pd.DataFrame(arr.transpose(1, 0, 2).reshape(-1, len(self.columns)), columns=self.columns)
        ts.insert(0, "vehicle", np.repeat(np.arange(B), n_rows))
        ts = ts.dropna(subset=["t"]).reset_index(drop=True)
        ts["saturated"] = ts["saturated"].astype(bool)
        return ts

    def summary_metrics(self, t_end: np.ndarray, rate: float) -> dict[str, np.ndarray]:
        """The per-vehicle metric columns of the summary."""
        acc = self.metrics.flush()
        n = np.maximum(acc["n"], 1)
        steps_flown = np.maximum(np.round(t_end * rate), 1)
        cols = {
            "rmse_ex": np.sqrt(acc["ex2"] / n),
            "mean_ex": acc["ex1"] / n,
            "max_ex": acc["exmax"],
            "rmse_eR": np.sqrt(acc["eR2"] / n),
            "max_eR": acc["eRmax"],
            "rmse_ex_all": np.sqrt(acc["ex2_all"] / steps_flown),
            "saturation_share": acc["sat"] / steps_flown,
        }
        cols.update({f"final_{c}": self.final_norms[:, j] for j, c in enumerate(self.norm_columns)})
        none_after = acc["n"] == 0  # stopped before the transient ended: no "after transient" metrics
        cols["rmse_ex"] = np.where(none_after, np.nan, cols["rmse_ex"])
        cols["mean_ex"] = np.where(none_after, np.nan, cols["mean_ex"])
        cols["rmse_eR"] = np.where(none_after, np.nan, cols["rmse_eR"])
        return cols


class OnlineMetrics:
    """Per-vehicle sums for the summary: ``|e_x|`` and ``|e_x|^2`` (all steps and after the transient), ``|e_R|^2``,
    maxima, saturated steps, counted while the vehicle is alive.

    Each period writes one row of a small history: the block's :attr:`COLUMNS` (at ``cols``), then
    whether the vehicle is alive; every ``chunk`` periods the rows are reduced at once (row writes
    per period instead of a dozen array operations). The C loop writes the same rows
    (quadnn/compiled/csrc/loop1.c, record, from ``cols``).
    """

    #: the block columns a period's history row holds, in order (the alive flag follows)
    COLUMNS = ("ex_norm", "eR_norm", "saturated")

    def __init__(self, B: int, k_transient: int, cols: Sequence[int], chunk: int = 256) -> None:
        self._cols = [int(c) for c in cols]
        self.cols = np.array(self._cols, np.int64)  # (for the C loop)
        self.h = np.zeros((chunk, len(self.COLUMNS) + 1, B))
        self.j, self.k0, self.k_tr = 0, 0, k_transient
        self.acc = {k: np.zeros(B) for k in ("ex1", "ex2", "ex2_all", "eR2", "exmax", "eRmax", "sat", "n")}

    def add(self, block: np.ndarray, alive: np.ndarray) -> None:
        """The period's row from its ``block (B, n_col)`` and ``alive (B,)``."""
        h = self.h[self.j]
        for r, c in enumerate(self._cols):
            h[r] = block[:, c]
        h[-1] = alive
        self.j += 1
        if self.j == len(self.h):
            self.flush()

    def flush(self) -> dict[str, np.ndarray]:
        h, acc = self.h[: self.j], self.acc
        alive = h[:, -1] > 0
        after = alive & (self.k0 + np.arange(self.j) >= self.k_tr)[:, None]
        ex, eR = h[:, 0], h[:, 1]  # COLUMNS' order
        acc["ex2_all"] += np.where(alive, ex * ex, 0.0).sum(0)
        acc["sat"] += np.where(alive, h[:, 2], 0.0).sum(0)
        acc["ex1"] += np.where(after, ex, 0.0).sum(0)
        acc["ex2"] += np.where(after, ex * ex, 0.0).sum(0)
        acc["eR2"] += np.where(after, eR * eR, 0.0).sum(0)
        if self.j:
            np.maximum(acc["exmax"], np.where(after, ex, 0.0).max(0), out=acc["exmax"])
            np.maximum(acc["eRmax"], np.where(after, eR, 0.0).max(0), out=acc["eRmax"])
        acc["n"] += after.sum(0)
        self.k0 += self.j
        self.j = 0
        return acc
