"""One flight from a composed config to its tables and figures, and the summary row of a sweep job."""

from __future__ import annotations

import logging
import subprocess
import time
import traceback
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import DictConfig

from quadnn.columns import units as units  # (re-exported: the tables' readers import it from here)
from quadnn.columns import write_atomic as write_atomic
from quadnn.config import Run, build, flatten
from quadnn.outputs import set_aside, written
from quadnn.params import ConfigError
from quadnn.plots import flight_figures
from quadnn.simulation import fly
from quadnn.status import Status

log = logging.getLogger("quadnn")
TIMING = [f"us_per_step_{k}" for k in ("controller", "plant", "logging", "total")]
ROOT = Path(__file__).resolve().parent.parent
#: the metrics every summary row has; ``final_norm_<weight><i>`` columns follow from the
#: controller's approximators (none for the plain geometric controller); est_*: NaN without sensing
#: or time series
METRICS = ["rmse_ex", "mean_ex", "max_ex", "rmse_eR", "max_eR", "rmse_ex_all", "saturation_share", "t_end",
           "real_time_factor", "build_time", "graph_sha256", "events_applied",
           "est_rmse_x", "est_rmse_R", "est_nees_mean"]  # fmt: skip


def git_revision() -> str:
    """Short git revision of the checkout, with ``-dirty`` when it has uncommitted changes."""
    try:
        rev = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True, timeout=10
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
        return (rev or "unknown") + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def summary_row(
    cfg: DictConfig,
    status: Status | str,
    reason: str,
    metrics: dict[str, Any],
    wall_time: float,
    overrides: list[str] | None = None,
    choices: dict[str, str] | None = None,
    identity: dict[str, str] | None = None,
    ids: dict[str, Any] | None = None,
    outputs: list[str] | None = None,
) -> pd.DataFrame:
    """One job's row: sweep and job ids, status, reason, metrics, timing, identity, the files the
    job wrote (``outputs``, with ``timeseries_rows`` and ``timeseries_vehicles`` taken from
    ``metrics``: what :func:`quadnn.outputs.verify_outputs` checks), and the config flattened to columns (lists as
    lists; a config value that is null, e.g. ``plant.fmu`` when the package's FMU is flown, is
    left out rather than stored as an all-null column)."""
    try:
        seed = int(cfg.sim.seed)
    except (TypeError, ValueError):  # an invalid config still gets its row
        seed = -1
    row: dict[str, Any] = {
        "sweep": str((ids or {}).get("sweep", "")),
        "job": int((ids or {}).get("job", 0)),
        "name": cfg.get("name", "flight"),
        "status": str(status),
        "reason": reason,
        "seed": seed,
        "git_rev": git_revision(),
        "wall_time": wall_time,
        **(identity or {"job_id": "", "code_digest": "", "fmu_identity": "", "inputs_digest": ""}),
    }
    row.update({m: metrics.get(m, "" if m == "graph_sha256" else float("nan")) for m in METRICS + TIMING})
    row.update({m: v for m, v in metrics.items() if m.startswith("final_norm_")})
    row["outputs"] = list(outputs or ["summary.parquet"])
    row["timeseries_rows"] = int(metrics.get("timeseries_rows", -1))
    row["timeseries_vehicles"] = int(metrics.get("timeseries_vehicles", -1))
    row["overrides"] = list(overrides or [])
    row.update({f"choice.{k}": v for k, v in (choices or {}).items()})
    try:
        row.update({k: v for k, v in flatten(cfg).items() if v is not None})
    except Exception:  # an invalid config still gets its row
        pass
    return pd.DataFrame([row])


def _log_progress(fraction: float) -> None:
    """One log line per 10 % of a flight (sweep jobs, where there is no progress bar)."""
    pct = int(round(fraction * 100))
    if pct % 10 == 0 and 0 < pct < 100:
        log.info("flight %d %% done", pct)


def run_flight(
    cfg: DictConfig,
    out_dir: Path,
    progress: bool = True,
    overrides: list[str] | None = None,
    choices: dict[str, str] | None = None,
    threads: int = 1,
    run: Run | None = None,
    identity: dict[str, str] | None = None,
    ids: dict[str, Any] | None = None,
) -> pd.DataFrame:
    """Validate, fly, and write ``timeseries.parquet``, ``summary.parquet`` and figures into ``out_dir``.

    An invalid config raises :class:`ConfigError` before anything runs. A diverging flight is a
    result (status ``diverged``); any other exception is caught, written as status ``failed``
    with its reason, and re-raised only if ``out_dir`` cannot be written.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    run = run or build(cfg)  # ConfigError here: nothing has started (``run``: built from ``cfg`` already)
    set_aside(out_dir, f"rerun as job_id {(identity or {}).get('job_id', '?')}")  # never two runs in one directory
    t0 = time.perf_counter()
    try:
        res = fly(run, progress=progress, threads=threads, on_progress=_log_progress if not progress else None)
        s = res.summary.iloc[0].to_dict()
        status, reason = s["status"], s["reason"]
        if res.timeseries is not None:
            ts = res.timeseries
            ts.insert(0, "name", run.cfg.name)
            ts.insert(0, "job", np.int64((ids or {}).get("job", 0)))  # every row says where it is from
            ts.insert(0, "sweep", str((ids or {}).get("sweep", "")))
            write_atomic(ts, out_dir / "timeseries.parquet")
            s["timeseries_rows"], s["timeseries_vehicles"] = len(ts), int(ts["vehicle"].nunique()) if len(ts) else 0
            if run.cfg.figures and len(ts):
                flight_figures(ts, out_dir / "figures", title=f"{run.cfg.name} ({run.cfg.controller.name})")
        timing = res.timing.per_step_us()
        s.update({f"us_per_step_{k}": v for k, v in timing.items()})
    except ConfigError:
        raise
    except Exception as exc:  # a failed job is a result too: keep its reason
        log.error("flight failed: %s", exc)
        s, status, reason = {}, Status.FAILED, f"{type(exc).__name__}: {exc}"[:500]
        (out_dir / "error.txt").write_text(traceback.format_exc())
    wall = float(s.get("wall_time", time.perf_counter() - t0))  # the flight's, one-off builds excluded
    row = summary_row(cfg, status, reason, s, wall, overrides, choices, identity, ids, written(out_dir))
    write_atomic(row, out_dir / "summary.parquet")  # last: a summary marks a complete job
    return row
