"""Resume by content: a job is skipped only when a complete summary of the same identity exists.

Each test changes what a job is without changing where it is written (the cases that used to
return another configuration's result) and checks that every summary matches its own job.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

FLY = Path(__file__).resolve().parent.parent / "experiments" / "fly.py"
COLLECT = Path(__file__).resolve().parent.parent / "experiments" / "collect.py"
#: (Hydra's basic launcher: the jobs in the fly.py process one after another; resume is the job's
#: business, and joblib's two workers would add ~7 s of start-up to each command)
QUICK = ["experiment=smoke", "sim.duration=0.3", "sim.transient=0.1", "wind=none", "hydra/launcher=basic"]


def _fly(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "HYDRA_FULL_ERROR": "0"}
    r = subprocess.run([sys.executable, str(FLY), *args], cwd=cwd, env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-3000:]
    return r


def _jobs(sweep: Path) -> list[tuple[dict, pd.Series]]:
    """(the job's own overrides, its summary row) for every job directory."""
    out = []
    for d in sorted(p for p in sweep.iterdir() if (p / "summary.parquet").exists()):
        overrides = dict(o.split("=", 1) for o in yaml.safe_load((d / ".hydra" / "overrides.yaml").read_text()))
        out.append((overrides, pd.read_parquet(d / "summary.parquet").iloc[0]))
    return out


def _logs(sweep: Path) -> str:
    return "".join(p.read_text() for p in sweep.glob("*/fly.log"))


@pytest.mark.slow
def test_reordered_overrides_rerun_the_renumbered_jobs(tmp_path):
    sweep = tmp_path / "sweep"
    _fly("-m", *QUICK, "controller=geometric,adaptive", "sim.seed=0,1", f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    _fly("-m", *QUICK, "sim.seed=0,1", "controller=geometric,adaptive", f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    jobs = _jobs(sweep)
    assert len(jobs) == 4
    for overrides, row in jobs:  # job 1 is (geometric, seed 1) the first time, (adaptive, seed 0) the second
        assert row["controller.name"] == overrides["controller"] and row["sim.seed"] == int(overrides["sim.seed"])
    assert "rerunning" in _logs(sweep) and "skipping" in _logs(sweep)  # jobs 0 and 3 are the same both times


@pytest.mark.slow
def test_an_edited_config_file_reruns_every_job_it_changes(tmp_path):
    conf = tmp_path / "myconf" / "experiment"
    conf.mkdir(parents=True)
    exp = conf / "mine.yaml"
    exp.write_text("# @package _global_\ndefaults:\n  - override /sim: short\nwind:\n  speed: 2.0\n")
    sweep = tmp_path / "sweep"
    args = ["-m", f"--config-dir={tmp_path / 'myconf'}", "experiment=mine", "sim.duration=0.3", "sim.transient=0.1",
            "controller=geometric", "sim.seed=0,1", "hydra/launcher=basic", f"hydra.sweep.dir={sweep}"]  # fmt: skip
    _fly(*args, cwd=tmp_path)
    exp.write_text(exp.read_text().replace("speed: 2.0", "speed: 5.0"))  # the user edits the YAML
    _fly(*args, cwd=tmp_path)
    rows = [row for _, row in _jobs(sweep)]
    assert [r["wind.speed"] for r in rows] == [5.0, 5.0]
    assert "skipping" not in _logs(sweep)


@pytest.mark.slow
def test_a_single_run_into_an_old_directory_gives_the_new_result(tmp_path):
    out = tmp_path / "run"
    _fly(*QUICK, "controller=geometric", f"hydra.run.dir={out}", cwd=tmp_path)
    _fly(*QUICK, "controller=adaptive", f"hydra.run.dir={out}", cwd=tmp_path)
    s = pd.read_parquet(out / "summary.parquet").iloc[0]
    cfg = yaml.safe_load((out / ".hydra" / "config.yaml").read_text())
    assert s["controller.name"] == cfg["controller"]["name"] == "adaptive"
    assert "final_norm_W1" in s.index  # the adaptive controller's columns: really flown again


@pytest.mark.slow
def test_the_same_command_twice_skips_every_job(tmp_path):
    sweep = tmp_path / "sweep"
    args = ["-m", *QUICK, "controller=geometric", "sim.seed=0,1", f"hydra.sweep.dir={sweep}"]
    _fly(*args, cwd=tmp_path)
    mtimes = [(sweep / j / "summary.parquet").stat().st_mtime_ns for j in ("0", "1")]
    _fly(*args, cwd=tmp_path)
    assert [(sweep / j / "summary.parquet").stat().st_mtime_ns for j in ("0", "1")] == mtimes
    assert _logs(sweep).count("complete summary of the same identity (ok), skipping") == 2


@pytest.mark.slow
def test_a_truncated_summary_is_reported_marked_corrupt_and_rerun(tmp_path):
    sweep = tmp_path / "sweep"
    args = ["-m", *QUICK, "controller=geometric", "sim.seed=0,1", f"hydra.sweep.dir={sweep}"]
    _fly(*args, cwd=tmp_path)
    path = sweep / "1" / "summary.parquet"
    path.write_bytes(path.read_bytes()[:100])  # a job killed while writing, before atomic writes
    c = subprocess.run([sys.executable, str(COLLECT), str(sweep)], capture_output=True, text=True)
    assert c.returncode == 1 and "{'corrupt': 1}" in c.stderr, c.stderr  # marked, and the table still written
    res = pd.read_parquet(sweep / "results.parquet")
    corrupt = res[res.status == "corrupt"]
    assert list(corrupt.job) == [1] and "summary.parquet" in corrupt.reason.iloc[0]
    _fly(*args, cwd=tmp_path)  # the same command reruns the corrupt job only
    assert "corrupt" in _logs(sweep) and "rerunning the job" in _logs(sweep)
    res = pd.read_parquet(sweep / "results.parquet")
    assert sorted(res.status) == ["ok", "ok"]


@pytest.mark.slow
def test_an_optuna_rerun_with_another_sampler_seed_reports_what_it_flew(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    sweep = tmp_path / "optuna"
    base = ["-m", "experiment=optuna_gains", "sim=short", "sim.duration=0.3", "sim.transient=0.1",
            "hydra.sweeper.n_trials=2", "hydra.sweeper.n_jobs=1", "hydra/launcher=basic",
            f"hydra.sweep.dir={sweep}"]  # fmt: skip
    _fly(*base, "hydra.sweeper.sampler.seed=0", cwd=tmp_path)
    first = {o["network.position.gamma_w"] for o, _ in _jobs(sweep)}
    _fly(*base, "hydra.sweeper.sampler.seed=1", cwd=tmp_path)
    jobs = _jobs(sweep)
    for overrides, row in jobs:  # every objective belongs to the parameters it was flown with
        for key in ("network.position.gamma_w", "network.position.gamma_v", "network.position.kappa"):
            assert row[key] == pytest.approx(float(overrides[key]), rel=1e-12), key
    assert {o["network.position.gamma_w"] for o, _ in jobs} != first  # the new seed drew new points
    best = yaml.safe_load((sweep / "optimization_results.yaml").read_text())["best_params"]
    flown = [{k: float(o[k]) for k in best} for o, _ in jobs]
    assert {k: float(v) for k, v in best.items()} in flown  # the reported best point was flown
