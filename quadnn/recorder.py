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
        segments = [
            ("t", ["t"]),
            ("state", list(layout.STATES)),
            ("reference", [f"xd_{i}" for i in V3] + [f"vd_{i}" for i in V3]),
            ("block", logged),
            ("vw", [f"vw_{i}" for i in V3]),
            ("Delta1", [f"Delta1_{i}" for i in V3]),
            ("Delta2", [f"Delta2_{i}" for i in V3]),
        ]
        self.columns: list[str] = [c for _, cols in segments for c in cols]
        self.seg: dict[str, slice] = {}
        i = 0
        for name, cols in segments:
            self.seg[name] = slice(i, i + len(cols))
            i += len(cols)
        self.col = {c: j for j, c in enumerate(self.block_columns)}
        self.norm_columns = [c for c in self.block_columns if c.startswith("norm_")]
        self.final_norms = np.zeros((B, len(self.norm_columns)))
        self._norm_idx = [self.col[c] for c in self.norm_columns]
        self.log_every = log_every
        self.n_log = (n_steps + log_every - 1) // log_every + 1 if log_every else 0
        self.log = np.full((self.n_log, B, len(self.columns)), np.nan) if self.n_log else None
        self._row = np.zeros((B, len(self.columns)))
        self.metrics = OnlineMetrics(B, k_transient)
        self.last_k = 0
        s = self.seg  # resolved once: record() runs every period
        self._t, self._state, self._ref, self._block = s["t"], s["state"], s["reference"], s["block"]
        # Delta1 and Delta2 are neighbours in the plant's outputs and in the log: one copy
        d1, d2 = layout.OUT["Delta1"], layout.OUT["Delta2"]
        assert d1.stop == d2.start and s["Delta1"].stop == s["Delta2"].start, "Delta1, Delta2 side by side"
        self._vw = s["vw"]
        self._deltas, self.out_deltas = slice(s["Delta1"].start, s["Delta2"].stop), slice(d1.start, d2.stop)

    def record(self, k: int, t: float, out: np.ndarray, xd: np.ndarray, block: np.ndarray, vw: np.ndarray,
               logged: np.ndarray) -> None:  # fmt: skip
        """Log step ``k`` for the vehicles in ``logged`` (straight into the log when all are)."""
        self.last_k = k
        if self.log is None or k % self.log_every:
            return
        last = self.log[k // self.log_every]
        dst = last if logged.all() else self._row
        dst[:, self._t] = t
        dst[:, self._state] = out[:, layout.STATE]
        dst[:, self._ref] = xd[..., :2, :].reshape(*xd.shape[:-2], 6)
        dst[:, self._block] = block[:, : self.n_block]
        dst[:, self._vw] = vw
        dst[:, self._deltas] = out[:, self.out_deltas]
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

    Each period writes one row of a small history; every ``chunk`` periods the rows are reduced
    at once (three row writes per period instead of a dozen array operations).
    """

    def __init__(self, B: int, k_transient: int, chunk: int = 256) -> None:
        self.h = np.zeros((chunk, 4, B))  # |e_x|, |e_R|, saturated, alive
        self.j, self.k0, self.k_tr = 0, 0, k_transient
        self.acc = {k: np.zeros(B) for k in ("ex1", "ex2", "ex2_all", "eR2", "exmax", "eRmax", "sat", "n")}

    def add(self, ex_n: np.ndarray, eR_n: np.ndarray, sat: np.ndarray, alive: np.ndarray) -> None:
        h = self.h[self.j]
        h[0], h[1], h[2], h[3] = ex_n, eR_n, sat, alive
        self.j += 1
        if self.j == len(self.h):
            self.flush()

    def flush(self) -> dict[str, np.ndarray]:
        h, acc = self.h[: self.j], self.acc
        alive = h[:, 3] > 0
        after = alive & (self.k0 + np.arange(self.j) >= self.k_tr)[:, None]
        ex, eR = h[:, 0], h[:, 1]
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
