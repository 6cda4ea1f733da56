"""Sweep bookkeeping: unique and resumable sweep directories, and the collection of job summaries."""

from __future__ import annotations

import fcntl
import hashlib
import logging
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml
from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.experimental.callback import Callback

from quadnn.columns import write_atomic
from quadnn.outputs import CorruptFileError, read_summary, verify_outputs

log = logging.getLogger("quadnn")

_LOCKS: list = []  # open lock files, held for the life of the sweep process


def sweep_dir_for(overrides: list[str], root: Path = Path("multirun")) -> Path:
    """``multirun/<experiment>-<hash>``: the same command maps to the same directory (so re-running
    it resumes), different commands to different ones; while a sweep runs it holds a lock, and a
    second sweep started meanwhile with the same command gets ``-2``, ``-3``, ...
    """
    key = " ".join(sorted(o for o in overrides if not o.startswith("hydra.")))
    exp = next((o.split("=", 1)[1] for o in overrides if o.startswith("experiment=")), "sweep")
    base = root / f"{exp.replace('/', '_')}-{hashlib.sha1(key.encode()).hexdigest()[:8]}"
    for n in range(1, 1000):
        d = base if n == 1 else base.with_name(f"{base.name}-{n}")
        d.mkdir(parents=True, exist_ok=True)
        f = open(d / ".sweep.lock", "w")  # noqa: SIM115 - held open on purpose
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            f.close()
            continue
        _LOCKS.append(f)
        return d
    raise RuntimeError(f"no free sweep directory next to {base}")


def expected_jobs(sweep_dir: Path) -> list[list[str]] | None:
    """The grid of a basic-sweeper sweep from its ``multirun.yaml``; None for other sweepers."""
    path = sweep_dir / "multirun.yaml"
    if not path.exists():
        return None
    cfg = yaml.safe_load(path.read_text())
    hydra_cfg = cfg.get("hydra", {})
    sweeper = str(hydra_cfg.get("sweeper", {}).get("_target_", ""))
    if "BasicSweeper" not in sweeper:
        return None

    overrides = list(hydra_cfg.get("overrides", {}).get("task", []))
    params = hydra_cfg.get("sweeper", {}).get("params") or {}
    given = {o.split("=", 1)[0].lstrip("+~") for o in overrides}  # the command line wins over the preset's grid
    overrides += [f"{k}={v}" for k, v in params.items() if k not in given]
    parsed = OverridesParser.create().parse_overrides(overrides)
    batches = BasicSweeper.split_arguments(parsed, None)
    return [list(job) for batch in batches for job in batch]


def collect(sweep_dir: str | Path, write: bool = True) -> pd.DataFrame:
    """Gather every job's ``summary.parquet`` under ``sweep_dir`` into one table.

    Jobs are kept whatever their status (ok, diverged, failed); a summary that cannot be read
    is a ``corrupt`` row with the reason; jobs of the grid that have no summary are ``missing``.
    Where the grid is known (the basic sweeper), a job directory whose overrides are not one of
    its jobs (left by an earlier, larger grid flown into the same directory) is not this sweep's:
    it is left out of the table, named in a warning, and its files are left where they are.
    Writes ``results.parquet`` (atomically); safe to re-run.
    """
    sweep_dir = Path(sweep_dir)
    if not sweep_dir.is_dir():
        raise FileNotFoundError(f"{sweep_dir} is not a directory")
    if not is_sweep(sweep_dir):
        raise NotASweepError(
            f"{sweep_dir} is not a sweep directory (no multirun.yaml and no job directories with a .hydra/ or a "
            "summary.parquet): give the directory a `quadnn-fly -m` run printed, e.g. multirun/paper_wind-1a2b3c4d"
        )

    grid = expected_jobs(sweep_dir)
    keys = None if grid is None else {_key(job) for job in grid}
    frames, seen, stale = [], set(), []
    for path in sorted(sweep_dir.glob("*/summary.parquet"), key=lambda p: _job_key(p.parent.name)):
        over = _job_overrides(path.parent)
        if _stale(over, keys):
            stale.append(path.parent.name)
            continue
        try:
            df = read_summary(path)
            if df["status"].iloc[0] in ("ok", "diverged"):
                bad = verify_outputs(path.parent, df.iloc[0].to_dict())
                if bad is not None:
                    raise CorruptFileError(path, f"its outputs are not the set it lists: {bad}")
        except CorruptFileError as exc:  # kept, marked, and rerun by the same sweep command
            df = pd.DataFrame([{"status": "corrupt", "reason": str(exc), "overrides": over}])
        df["job"] = _job_number(path.parent.name)  # the directory's number (older summaries had none)
        frames.append(df)
        seen.add(_key(over))
    for job_dir in sorted(sweep_dir.iterdir(), key=lambda p: _job_key(p.name)):
        if job_dir.is_dir() and (job_dir / ".hydra").is_dir() and not (job_dir / "summary.parquet").exists():
            over = _job_overrides(job_dir)
            if _stale(over, keys):
                stale.append(job_dir.name)
                continue
            frames.append(_missing(job_dir.name, "started but wrote no summary (killed or crashed)", over))
            seen.add(_key(over))
    if stale:
        log.warning("%s: job directories %s are not jobs of this sweep's grid (multirun.yaml; left by an earlier "
                    "grid in the same directory): left out of results.parquet, their files kept", sweep_dir,
                    sorted(stale, key=_job_key))  # fmt: skip
    for job in grid or []:
        if _key(job) not in seen:
            frames.append(_missing("", "never started", job))
    results = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=["job", "status"])
    results = _analyst_columns(uniform_columns(results), sweep_dir)
    if write:
        write_atomic(results, sweep_dir / "results.parquet")
    return results


class NotASweepError(FileNotFoundError):
    """A directory that holds no sweep: nothing is collected or written there."""


def is_sweep(sweep_dir: Path) -> bool:
    """Whether ``sweep_dir`` holds a sweep: Hydra's ``multirun.yaml``, or a job directory."""
    if (sweep_dir / "multirun.yaml").is_file():
        return True
    return any(
        d.is_dir() and ((d / ".hydra").is_dir() or (d / "summary.parquet").exists()) for d in sweep_dir.iterdir()
    )


def _key(overrides: list[str]) -> str:
    """A job's overrides in a form that does not depend on their order (grid jobs against job directories)."""
    return " ".join(sorted(overrides))


def _stale(overrides: list[str], grid_keys: set[str] | None) -> bool:
    """Whether a job directory's recorded ``overrides`` are not one of the grid's jobs (``grid_keys``,
    by :func:`_key`; None: the grid is not known). A directory without recorded overrides is kept."""
    return grid_keys is not None and bool(overrides) and _key(overrides) not in grid_keys


def _missing(job: str, reason: str, overrides: list[str]) -> pd.DataFrame:
    """The row of a job of the grid without a summary."""
    row = {"job": _job_number(job), "status": "missing", "reason": reason, "overrides": list(overrides)}
    return pd.DataFrame([row])


def _job_number(name: str) -> int:
    """A job directory's number; -1 for a job of the grid that has none (never started)."""
    return int(name) if name.isdigit() else -1


def swept_keys(sweep_dir: Path) -> list[str]:
    """The config keys a sweep varies: its preset's grid and the command line's lists and ranges."""
    path = sweep_dir / "multirun.yaml"
    if not path.exists():
        return []
    hydra_cfg = (yaml.safe_load(path.read_text()) or {}).get("hydra", {})
    keys = list((hydra_cfg.get("sweeper", {}).get("params") or {}).keys())
    for o in hydra_cfg.get("overrides", {}).get("task", []):
        key, _, value = str(o).partition("=")
        if "," in value or value.startswith(("range(", "choice(", "interval(")):
            keys.append(key.lstrip("+~"))
    return sorted(set(keys))


def _analyst_columns(results: pd.DataFrame, sweep_dir: Path) -> pd.DataFrame:
    """Sweep id and swept keys on every row, job numbers as integers, no all-null columns."""
    results["sweep"] = sweep_dir.name
    results["swept_keys"] = [swept_keys(sweep_dir)] * len(results)
    results["job"] = results["job"].astype("int64")
    first = ["sweep", "job"]
    results = results[first + [c for c in results.columns if c not in first]]
    return results.dropna(axis=1, how="all")


def uniform_columns(df: pd.DataFrame) -> pd.DataFrame:
    """A column whose jobs disagree on the type (e.g. ``network.position.hidden``: 10 for ``mlp``,
    ``"[8, 8]"`` for ``deep``) becomes text in every row, so that Parquet can store it."""
    for c in [c for c in df.columns if df[c].dtype.kind == "O"]:
        kinds = {_kind(v) for v in df[c] if v is not None and not (isinstance(v, float) and v != v)}
        if len(kinds) > 1:
            df[c] = [None if v is None or (isinstance(v, float) and v != v) else str(v) for v in df[c]]
    return df


def _kind(v: Any) -> str:
    """What Parquet must store: numbers together, then text, lists, the rest by type."""
    if isinstance(v, bool):
        return "bool"
    if isinstance(v, int | float | np.integer | np.floating):
        return "number"
    if isinstance(v, list | tuple | np.ndarray):
        return "list"
    return type(v).__name__


def _job_key(name: str) -> tuple[int, str]:
    return (int(name), name) if name.isdigit() else (1 << 30, name)


def _job_overrides(job_dir: Path) -> list[str]:
    p = job_dir / ".hydra" / "overrides.yaml"
    return [str(o) for o in yaml.safe_load(p.read_text()) or []] if p.exists() else []


TABLE_COLUMNS = [
    "job",
    "status",
    "choice.variant",
    "choice.controller",
    "controller.name",
    "trajectory.name",
    "wind.speed",
    "sim.seed",
    "network.position.activation",
    "network.position.hidden",
    "rmse_ex",
    "max_ex",
    "rmse_eR",
    "saturation_share",
    "wall_time",
    "reason",
]


def table(results: pd.DataFrame, columns: list[str] | None = None) -> str:
    cols = [c for c in (columns or TABLE_COLUMNS) if c in results.columns and results[c].notna().any()]
    df = results[cols].copy()
    if "reason" in df:
        df["reason"] = df["reason"].fillna("").astype(str).str.slice(0, 60)
    return df.to_string(index=False, float_format=lambda v: f"{v:.4g}")


def aggregate(results: pd.DataFrame, by: list[str]) -> pd.DataFrame:
    """Mean and spread of the metrics over seeds for each group of ``by``; counts every status."""
    by = [b for b in by if b in results.columns]
    ok = results[results["status"] == "ok"]
    stats = ok.groupby(by)["rmse_ex"].agg(
        rmse_ex_mean="mean", rmse_ex_std="std", rmse_ex_min="min", rmse_ex_max="max", runs_ok="count"
    )
    counts = results.groupby(by)["status"].value_counts().unstack(fill_value=0)
    return stats.join(counts, how="outer").reset_index()


#: the statuses that make a sweep's command exit non-zero (``diverged`` is a result, not a failure)
BAD = ("failed", "corrupt", "missing")
#: what the last :class:`CollectCallback` of this process found: status -> count (None: it failed)
LAST_COUNTS: dict[str, int] | None = None


def status_counts(results: pd.DataFrame) -> dict[str, int]:
    """Status -> number of jobs, most frequent first."""
    return {str(k): int(v) for k, v in results["status"].value_counts().items()} if len(results) else {}


def bad_jobs(counts: dict[str, int]) -> dict[str, int]:
    """The part of :func:`status_counts` whose statuses are in :data:`BAD`."""
    return {k: v for k, v in counts.items() if k in BAD}


class CollectCallback(Callback):
    """Hydra callback: collect the sweep when a multirun ends (also after some jobs failed), and
    leave the counts in :data:`LAST_COUNTS` for ``quadnn-fly``'s exit code."""

    def on_multirun_end(self, config: Any, **kwargs: Any) -> None:
        global LAST_COUNTS
        sweep_dir = Path(str(config.hydra.sweep.dir))
        LAST_COUNTS = None
        try:
            results = collect(sweep_dir)
            summarise_to_log(results, sweep_dir)
            LAST_COUNTS = status_counts(results)
        except Exception as exc:  # collection must never hide the sweep's own outcome
            log.error("collecting %s failed: %s", sweep_dir, exc)


def summarise_to_log(results: pd.DataFrame, sweep_dir: Path) -> None:
    log.info("collected %d jobs into %s: %s", len(results), sweep_dir / "results.parquet", status_counts(results))


def markdown_by_wind(results: pd.DataFrame, row: str, panel: str | None = None, metric: str = "rmse_ex") -> str:
    """A Markdown table: one row per ``row`` value (per ``panel`` value if given), one column per
    wind speed, each cell ``mean (min-max)`` of ``metric`` (default the position RMSE after the
    transient) over the seeds that flew, with ``, k div`` when k seeds diverged (or ``all div``)."""
    speeds = sorted(results["wind.speed"].dropna().unique())
    head = ([panel] if panel else []) + [row] + [f"{v:g} m/s" for v in speeds]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    keys = [panel, row] if panel else [row]
    groups = dict(list(results.groupby(keys, sort=False)))
    order = sorted(groups, key=lambda k: list(results[panel].unique()).index(k[0])) if panel else list(groups)
    for key in order:  # panel by panel, rows in the order the sweep ran them
        grp = groups[key]
        cells = []
        for v in speeds:
            g = grp[grp["wind.speed"] == v]
            ok, bad = g[g["status"] == "ok"][metric], int((g["status"] != "ok").sum())
            cell = f"{ok.mean():.3f} ({ok.min():.3f}-{ok.max():.3f})" if len(ok) else "all div"
            cells.append(cell + (f", {bad} div" if bad and len(ok) else ""))
        label = list(key) if isinstance(key, tuple) else [key]
        lines.append("| " + " | ".join([str(k) for k in label] + cells) + " |")
    return "\n".join(lines)
