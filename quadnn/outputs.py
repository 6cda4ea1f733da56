"""A job's directory: the files a job writes, the earlier run's set aside before a rerun, the set
verified against what its summary lists, and the summary read back.

Reading and checking a sweep's outputs needs none of the flight's machinery (torch, the plant),
so :mod:`quadnn.sweep` and ``quadnn-collect`` import this and not :mod:`quadnn.results`.
"""

from __future__ import annotations

import logging
import os
import shutil
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow.parquet as pq

from quadnn.status import Status

log = logging.getLogger("quadnn")


class CorruptFileError(Exception):
    """A result file that exists but cannot be read back (truncated, not Parquet, wrong content)."""

    def __init__(self, path: Path, reason: str) -> None:
        super().__init__(f"corrupt {path}: {reason}")
        self.path, self.reason = path, reason


#: what a job writes into its directory; the summary, written last, lists which of these it wrote
OUTPUTS = ("summary.parquet", "timeseries.parquet", "error.txt", "figures")
#: where a rerun moves the outputs of the run before it (the one set before that is removed,
#: unless the run before flew nothing: :func:`set_aside`)
PREVIOUS = ".previous"
_PNG = b"\x89PNG\r\n\x1a\n"


def set_aside(out_dir: Path, why: str) -> Path | None:
    """Move every output of an earlier run of ``out_dir`` into ``out_dir/.previous/`` (replacing
    the set that was there) with a ``why.txt``, so that the directory never mixes two runs and a
    rerun that fails leaves the old results out of the tables but not lost; None if there was none.

    A set that holds no flight (a ``failed`` summary and no time series: a job that could not be
    built, or whose flight raised) never replaces one that does: it is removed instead, so two
    failed reruns in a row still leave the last flown results in ``.previous/``."""

    present = [out_dir / n for n in OUTPUTS if (out_dir / n).exists() or (out_dir / n).is_symlink()]
    if not present:
        return None
    prev = out_dir / PREVIOUS
    if prev.exists() and _flown(prev) and not _flown(out_dir):
        for p in present:
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p)
            else:
                p.unlink()
        log.info("%s: the earlier failed attempt is removed; %s keeps the last flown run (%s)", out_dir, prev, why)
        return prev
    if prev.exists():
        shutil.rmtree(prev)
    prev.mkdir()
    for p in present:
        os.replace(p, prev / p.name)
    (prev / "why.txt").write_text(f"{time.strftime('%Y-%m-%dT%H:%M:%S')} set aside: {why}\n")
    log.info("%s: the previous outputs are set aside in %s (%s)", out_dir, prev, why)
    return prev


def _flown(out_dir: Path) -> bool:
    """Whether ``out_dir``'s outputs hold a flight: a time series, or a summary that is not a
    readable ``failed`` row (an unreadable one counts as flown: it is kept, not judged)."""
    if (out_dir / "timeseries.parquet").exists():
        return True
    path = out_dir / "summary.parquet"
    if not path.exists():
        return False
    try:
        return read_summary(path)["status"].iloc[0] != Status.FAILED
    except CorruptFileError:
        return True


def verify_outputs(out_dir: Path, row: dict[str, Any]) -> str | None:
    """Why the files of a job whose summary is ``row`` are not the complete set it says it wrote
    (a missing, empty, unreadable or inconsistent file, named), or None when they are."""

    outputs = row.get("outputs")
    if outputs is None or (isinstance(outputs, float) and outputs != outputs):
        return "the summary lists no outputs (written by an older quadnn)"
    for name in list(outputs):
        path = out_dir / str(name)
        if not path.is_file() or path.is_symlink() or path.stat().st_size == 0:
            return f"{path}: missing or empty"
        if path.suffix == ".png" and path.read_bytes()[:8] != _PNG:
            return f"{path}: not a PNG file"
    if "timeseries.parquet" in list(outputs):
        path = out_dir / "timeseries.parquet"
        try:
            meta = pq.ParquetFile(path).metadata
            vehicles = pq.read_table(path, columns=["vehicle"]).column("vehicle").to_numpy()
        except Exception as exc:
            return f"{path}: unreadable ({type(exc).__name__}: {' '.join(str(exc).split())[:160]})"
        if meta.num_rows != int(row.get("timeseries_rows", -1)):
            return f"{path}: {meta.num_rows} rows, the summary says {row.get('timeseries_rows')}"
        ids = np.unique(vehicles)
        n = int(row.get("timeseries_vehicles", -1))
        if len(ids) != n or (n and (ids[0] != 0 or ids[-1] != n - 1)):
            return f"{path}: vehicles {ids[:8].tolist()}..., the summary says {n} vehicles numbered from 0"
    return None


def written(out_dir: Path) -> list[str]:
    """The outputs in ``out_dir`` (figures one by one), as the summary lists them."""
    names = [n for n in ("timeseries.parquet", "error.txt") if (out_dir / n).is_file()]
    fig = out_dir / "figures"
    names += sorted(f"figures/{p.name}" for p in fig.glob("*")) if fig.is_dir() else []
    return ["summary.parquet", *names]


def read_summary(path: Path) -> pd.DataFrame:
    """A job's summary (one row with a status); :class:`CorruptFileError` if it cannot be read as one."""
    try:
        df = pd.read_parquet(path)
    except Exception as exc:
        raise CorruptFileError(path, f"{type(exc).__name__}: {' '.join(str(exc).split())[:200]}") from None
    if len(df) != 1 or "status" not in df.columns or df["status"].iloc[0] not in set(Status):
        raise CorruptFileError(path, "not a one-row summary with a status")
    return df
