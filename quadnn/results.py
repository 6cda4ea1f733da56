"""One flight from a composed config to its tables and figures, and the summary row of a sweep job."""

from __future__ import annotations

import logging
import os
import subprocess
import time
import traceback
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import DictConfig

from quadnn import columns
from quadnn.config import Run, build, flatten
from quadnn.params import ConfigError
from quadnn.plots import flight_figures
from quadnn.simulation import fly
from quadnn.status import Status

log = logging.getLogger("quadnn")
TIMING = [f"us_per_step_{k}" for k in ("controller", "plant", "logging", "total")]
ROOT = Path(__file__).resolve().parent.parent
#: the metrics every summary row has; ``final_norm_<weight><i>`` columns follow from the
#: controller's approximators (none for the plain geometric controller)
METRICS = ["rmse_ex", "max_ex", "rmse_eR", "max_eR", "rmse_ex_all", "saturation_share", "t_end", "real_time_factor",
           "build_time", "graph_sha256"]  # fmt: skip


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


class CorruptFileError(Exception):
    """A result file that exists but cannot be read back (truncated, not Parquet, wrong content)."""

    def __init__(self, path: Path, reason: str) -> None:
        super().__init__(f"corrupt {path}: {reason}")
        self.path, self.reason = path, reason


def write_atomic(df: pd.DataFrame, path: Path) -> Path:
    """Write ``df`` to ``path`` (Parquet) through a temporary name and a rename: readers see the old
    file or the new one, never half of one. Each field carries its unit and description as Parquet
    field metadata (:mod:`quadnn.columns`; read back with :func:`units`)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        table = pa.Table.from_pandas(df, preserve_index=False)
        fields = []
        for f in table.schema:
            meta = {k: v for k, v in (("unit", columns.unit(f.name)), ("description", columns.description(f.name)))
                    if v}  # fmt: skip
            fields.append(f.with_metadata(meta) if meta else f)
        pq.write_table(table.cast(pa.schema(fields, metadata=table.schema.metadata)), tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def units(path: str | Path) -> dict[str, str]:
    """Column -> unit of a table quadnn wrote (from its Parquet field metadata); columns without
    a unit (ids, names, statuses) are absent."""
    import pyarrow.parquet as pq

    schema = pq.read_schema(path)
    return {f.name: f.metadata[b"unit"].decode() for f in schema if f.metadata and b"unit" in f.metadata}


def read_summary(path: Path) -> pd.DataFrame:
    """A job's summary (one row with a status); :class:`CorruptFileError` if it cannot be read as one."""
    try:
        df = pd.read_parquet(path)
    except Exception as exc:
        raise CorruptFileError(path, f"{type(exc).__name__}: {' '.join(str(exc).split())[:200]}") from None
    if len(df) != 1 or "status" not in df.columns or df["status"].iloc[0] not in set(Status):
        raise CorruptFileError(path, "not a one-row summary with a status")
    return df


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
) -> pd.DataFrame:
    """One job's row: sweep and job ids, status, reason, metrics, timing, identity, and the config
    flattened to columns (lists as lists; a config value that is null, e.g. ``plant.fmu`` when the
    package's FMU is flown, is left out rather than stored as an all-null column)."""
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
        **(identity or {"job_id": "", "code_digest": "", "fmu_sha256": ""}),
    }
    row.update({m: metrics.get(m, "" if m == "graph_sha256" else float("nan")) for m in METRICS + TIMING})
    row.update({m: v for m, v in metrics.items() if m.startswith("final_norm_")})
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
    for stale in ("summary.parquet", "timeseries.parquet", "error.txt"):  # a rerun replaces every output
        (out_dir / stale).unlink(missing_ok=True)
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
    row = summary_row(cfg, status, reason, s, wall, overrides, choices, identity, ids)
    write_atomic(row, out_dir / "summary.parquet")  # last: a summary marks a complete job
    return row
