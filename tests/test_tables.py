"""Tables for analysts (issue 13): ids on every row, units and meanings as Parquet metadata, lists as
lists, no all-null columns, and DuckDB queries across sweeps without casts."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq
import pytest

from quadnn.results import units

FLY = Path(__file__).resolve().parent.parent / "experiments" / "fly.py"


@pytest.fixture(scope="module")
def sweeps(tmp_path_factory) -> Path:
    """Two small sweeps (smoke scenario, 2 seeds each, different controllers) under one root."""
    root = tmp_path_factory.mktemp("sweeps")
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    for name, ctrl in (("a", "adaptive"), ("b", "geometric")):
        args = [
            "-m",
            "experiment=smoke",
            f"controller={ctrl}",
            "sim.seed=0,1",
            f"hydra.sweep.dir={root / name}",
            "hydra/launcher=basic",
        ]  # the jobs in this process: the tables are the same, two worker start-ups fewer
        r = subprocess.run([sys.executable, str(FLY), *args], cwd=root, env=env, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr[-3000:]
    return root


@pytest.mark.slow
def test_every_row_says_which_sweep_and_job_it_is(sweeps):
    res = pd.read_parquet(sweeps / "a" / "results.parquet")
    assert list(res["sweep"]) == ["a", "a"] and list(res["job"]) == [0, 1]
    assert res["job"].dtype == "int64"
    assert list(res["swept_keys"].iloc[0]) == ["sim.seed"]  # the command line's list is the swept key
    ts = pd.read_parquet(sweeps / "a" / "1" / "timeseries.parquet")
    assert set(ts["sweep"]) == {"a"} and set(ts["job"]) == {1} and ts["job"].dtype == "int64"
    assert not [c for c in res.columns if res[c].isna().all()]  # no all-null columns (plant.fmu is left out)
    assert "plant.fmu" not in res.columns


@pytest.mark.slow
def test_units_and_meanings_are_parquet_field_metadata(sweeps):
    res_path = sweeps / "a" / "results.parquet"
    u = units(res_path)
    assert u["rmse_ex"] == "m" and u["rmse_eR"] == "1" and u["vehicle.m"] == "kg" and u["sim.rate"] == "Hz"
    assert u["vehicle.J"] == "kg.m2" and u["wall_time"] == "s"
    field = pq.read_schema(res_path).field("rmse_ex")
    assert b"sim.transient" in field.metadata[b"description"]  # says it excludes the transient
    tu = units(sweeps / "a" / "0" / "timeseries.parquet")
    assert (tu["t"], tu["x_1"], tu["ex_1"], tu["f"], tu["M_2"], tu["omega_3"]) == ("s", "m", "m", "N", "N.m", "rad/s")
    assert (tu["Delta1_bar_1"], tu["dOmega_c_1"], tu["vw_1"]) == ("N", "rad/s2", "m/s")
    assert "sweep" not in tu and "job" not in tu  # ids have no unit


@pytest.mark.slow
def test_lists_are_parquet_lists(sweeps):
    schema = pq.read_schema(sweeps / "a" / "results.parquet")
    assert str(schema.field("vehicle.J").type) == "list<element: double>"
    assert str(schema.field("overrides").type) == "list<element: string>"
    assert str(schema.field("swept_keys").type) == "list<element: string>"


@pytest.mark.slow
def test_duckdb_queries_across_sweeps_without_casts(sweeps):
    duckdb = pytest.importorskip("duckdb")
    con = duckdb.connect()
    results = f"read_parquet('{sweeps}/*/results.parquet', union_by_name = true)"
    series = f"read_parquet('{sweeps}/*/*/timeseries.parquet', union_by_name = true)"
    rows = con.execute(
        f'SELECT sweep, job, "controller.name", "vehicle.J"[3], list_contains(swept_keys, \'sim.seed\') '
        f"FROM {results} WHERE job >= 1 ORDER BY sweep"
    ).fetchall()
    assert rows == [("a", 1, "adaptive", 0.1377, True), ("b", 1, "geometric", 0.1377, True)]
    joined = con.execute(
        f'SELECT r.sweep, r.job, count(*), max(ts.t), any_value(r."controller.name") FROM {series} ts '
        f"JOIN {results} r USING (sweep, job) GROUP BY r.sweep, r.job ORDER BY r.sweep, r.job"
    ).fetchall()
    assert [(s, j) for s, j, *_ in joined] == [("a", 0), ("a", 1), ("b", 0), ("b", 1)]
    steps = {n for _, _, n, _, _ in joined}
    assert len(steps) == 1 and steps.pop() > 100  # every job's time series joined to its own row
