"""A job directory's earlier run set aside before a rerun (quadnn.outputs.set_aside): never two runs
mixed, and the last flown results never lost to failed attempts."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from quadnn.outputs import PREVIOUS, set_aside


def _run(out: Path, status: str, tag: str, flown: bool) -> None:
    """A job's outputs as the app writes them: a one-row summary, and a time series if it flew."""
    out.mkdir(parents=True, exist_ok=True)
    pd.DataFrame({"status": [status], "tag": [tag]}).to_parquet(out / "summary.parquet")
    if flown:
        pd.DataFrame({"t": [0.0, 0.002], "vehicle": [0, 0]}).to_parquet(out / "timeseries.parquet")


def _tag(out: Path) -> str:
    return str(pd.read_parquet(out / "summary.parquet")["tag"].iloc[0])


def test_a_rerun_moves_the_flown_run_aside_and_replaces_an_older_one(tmp_path):
    assert set_aside(tmp_path, "first run") is None  # nothing there yet
    _run(tmp_path, "ok", "A", flown=True)
    prev = set_aside(tmp_path, "rerun as B")
    assert prev == tmp_path / PREVIOUS and _tag(prev) == "A" and (prev / "timeseries.parquet").is_file()
    assert not (tmp_path / "summary.parquet").exists()  # the directory is empty for the new run
    assert "rerun as B" in (prev / "why.txt").read_text()
    _run(tmp_path, "diverged", "B", flown=True)  # a diverged flight is a result: it replaces A
    set_aside(tmp_path, "rerun as C")
    assert _tag(prev) == "B"


def test_two_failed_reruns_in_a_row_keep_the_last_flown_run(tmp_path):
    # the bug this pins (found 2026-12-25): the second failed rerun moved the first one's failed row
    # into .previous/, replacing the flown run that the first had set aside there
    _run(tmp_path, "ok", "A", flown=True)
    set_aside(tmp_path, "the rerun could not be built (ConfigError)")
    _run(tmp_path, "failed", "F1", flown=False)  # the failed row the app writes after it
    prev = set_aside(tmp_path, "the rerun could not be built (ConfigError)")
    assert prev == tmp_path / PREVIOUS and _tag(prev) == "A" and (prev / "timeseries.parquet").is_file()
    assert not (tmp_path / "summary.parquet").exists()  # the failed attempt is removed, not mixed in
    _run(tmp_path, "failed", "F2", flown=False)
    set_aside(tmp_path, "rerun as B")  # and a good rerun after them still finds A kept
    assert _tag(prev) == "A"


def test_without_a_flown_run_kept_a_failed_one_is_set_aside_as_before(tmp_path):
    _run(tmp_path, "failed", "F1", flown=False)
    set_aside(tmp_path, "rerun")
    _run(tmp_path, "failed", "F2", flown=False)
    set_aside(tmp_path, "rerun")
    assert _tag(tmp_path / PREVIOUS) == "F2"  # nothing flown to keep: the latest failure is there


def test_an_unreadable_summary_counts_as_flown_and_is_kept(tmp_path):
    # a truncated summary is not judged a failure: it is kept like any flown run
    _run(tmp_path, "ok", "A", flown=True)
    set_aside(tmp_path, "rerun")
    (tmp_path / "summary.parquet").write_bytes(b"PAR1 truncated")
    set_aside(tmp_path, "rerun")
    assert (tmp_path / PREVIOUS / "summary.parquet").read_bytes() == b"PAR1 truncated"
