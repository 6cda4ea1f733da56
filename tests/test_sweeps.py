"""Hydra runs and sweeps through experiments/fly.py on the real launchers, collection and resume."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from quadnn.outputs import read_summary, verify_outputs

ROOT = Path(__file__).resolve().parent.parent
FLY = ROOT / "experiments" / "fly.py"
COLLECT = ROOT / "experiments" / "collect.py"


def _run(*args: str, cwd: Path, timeout: int = 600) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONUNBUFFERED": "1", "HYDRA_FULL_ERROR": "0"}
    return subprocess.run(
        [sys.executable, str(FLY), *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout
    )


@pytest.mark.slow
def test_single_run_writes_tables_and_figures(tmp_path):
    out = tmp_path / "run"
    r = _run("experiment=smoke", "figures=true", f"hydra.run.dir={out}", cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    ts = pd.read_parquet(out / "timeseries.parquet")
    s = pd.read_parquet(out / "summary.parquet")
    assert len(s) == 1 and s.status.iloc[0] == "ok" and ts.t.max() == pytest.approx(1.0)
    for col in (
        "vehicle.m",
        "network.position.activation",
        "choice.controller",
        "overrides",
        "seed",
        "git_rev",
        "rmse_ex",
        "max_ex",
        "saturation_share",
        "final_norm_W1",
        "wall_time",
        "reason",
    ):
        assert col in s.columns, col
    assert s["choice.controller"].iloc[0] == "adaptive" and "experiment=smoke" in list(s.overrides.iloc[0])
    assert {p.name for p in (out / "figures").glob("*.png")} >= {
        "position.png",
        "errors.png",
        "disturbance.png",
        "weights.png",
        "rotors_wind.png",
    }
    assert f"job {out} finished in" in (out / "fly.log").read_text()  # a single run is named by its directory


@pytest.mark.slow
def test_invalid_config_fails_before_any_simulation(tmp_path):
    out = tmp_path / "bad"
    t0 = time.perf_counter()
    r = _run("vehicle.m=-1", f"hydra.run.dir={out}", cwd=tmp_path)
    assert r.returncode == 2
    assert "vehicle.m = -1" in (r.stdout + r.stderr) and "> 0" in (r.stdout + r.stderr)
    assert not (out / "timeseries.parquet").exists()
    assert time.perf_counter() - t0 < 60


@pytest.mark.slow
def test_joblib_sweep_keeps_failed_and_diverged_jobs_collects_and_resumes(tmp_path):
    bad_fmu = tmp_path / "broken.fmu"
    bad_fmu.write_bytes(b"not a zip archive")
    sweep = tmp_path / "sweep"
    args = [
        "-m",
        "experiment=smoke",
        "controller=geometric",
        f"plant.fmu=null,{bad_fmu}",
        "sim.max_position_error=1.0,0.001",  # 1 mm: the figure-eight's first periods leave it (diverged)
        "wind=none",
        f"hydra.sweep.dir={sweep}",
    ]
    r = _run(*args, cwd=tmp_path)
    assert r.returncode == 1 and "2 of 4 jobs are {'failed': 2}" in r.stderr, r.stderr[-3000:]  # diverged: a result
    res = pd.read_parquet(sweep / "results.parquet")  # written by the end-of-multirun callback
    assert len(res) == 4
    status = dict(
        zip(
            res.overrides.map(" ".join).str.contains("broken") + 2 * res.overrides.map(" ".join).str.contains("=0.001"),
            res.status,
            strict=True,
        )  # fmt: skip
    )
    assert status[0] == "ok" and status[2] == "diverged"
    assert status[1] == "failed" and status[3] == "failed"
    failed = res[res.status == "failed"]
    assert failed.reason.str.contains("broken.fmu|zip", regex=True).all()
    diverged = res[res.status == "diverged"].reason.iloc[0]
    assert "position error > 0.001 m" in diverged

    # resume: remove one finished job's summary; the same command reruns only that job
    ok_job = str(res[res.status == "ok"].job.iloc[0])
    (sweep / ok_job / "summary.parquet").unlink()
    other = sweep / str(res[res.status == "diverged"].job.iloc[0]) / "summary.parquet"
    mtime = other.stat().st_mtime_ns
    r2 = _run("--allow-failed", *args, cwd=tmp_path)  # told to, a sweep with failed jobs exits 0
    assert r2.returncode == 0, r2.stderr[-3000:]
    assert (sweep / ok_job / "summary.parquet").exists()
    assert other.stat().st_mtime_ns == mtime  # not rerun
    logs = "".join(p.read_text() for p in sweep.glob("*/fly.log"))
    assert "complete summary of the same identity (diverged), skipping" in logs

    # collect by hand marks a job of the grid that never ran as missing
    import shutil

    shutil.rmtree(sweep / ok_job)
    c = subprocess.run([sys.executable, str(COLLECT), str(sweep)], capture_output=True, text=True, timeout=120)
    assert c.returncode == 1 and "{'failed': 2, 'missing': 1}" in c.stderr, (
        c.stderr
    )  # the table is written all the same
    res2 = pd.read_parquet(sweep / "results.parquet")
    assert (res2.status == "missing").sum() == 1 and "missing" in c.stdout
    assert len(res2) == 4


def test_sweeps_started_together_get_their_own_directories(tmp_path):
    sys.path.insert(0, str(ROOT))
    from quadnn.sweep import _LOCKS, sweep_dir_for

    a = sweep_dir_for(["experiment=smoke", "sim.seed=1,2"], tmp_path)
    b = sweep_dir_for(["experiment=smoke", "sim.seed=1,2"], tmp_path)  # same command while a runs
    c = sweep_dir_for(["experiment=smoke", "sim.seed=3,4"], tmp_path)
    assert len({a, b, c}) == 3 and b.name == a.name + "-2"
    for f in list(_LOCKS):
        f.close()
        _LOCKS.remove(f)
    assert sweep_dir_for(["sim.seed=1,2", "experiment=smoke"], tmp_path) == a  # same command: resumes


@pytest.mark.slow
def test_default_multirun_directory_is_resumable_and_unique(tmp_path):
    r = _run("-m", "experiment=smoke", "controller=geometric", "sim.seed=0,1", cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    dirs = list((tmp_path / "multirun").iterdir())
    assert len(dirs) == 1 and dirs[0].name.startswith("smoke-")
    res = pd.read_parquet(dirs[0] / "results.parquet")
    assert sorted(res["sim.seed"]) == [0, 1] and (res.status == "ok").all()


@pytest.mark.slow
def test_submitit_launcher_in_local_mode(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    sweep = tmp_path / "submitit"
    r = _run(
        "-m",
        "experiment=smoke",
        "controller=geometric",
        "sim.seed=0,1",
        "hydra/launcher=submitit_local",
        "hydra.launcher.timeout_min=10",
        f"hydra.sweep.dir={sweep}",
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    res = pd.read_parquet(sweep / "results.parquet")
    assert len(res) == 2 and (res.status == "ok").all()
    assert (sweep / ".submitit").is_dir()


@pytest.mark.slow
def test_optuna_sweeper_tunes_the_adaptation_gains(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    sweep = tmp_path / "optuna"
    r = _run(
        "-m",
        "experiment=optuna_gains",
        "sim=short",
        "hydra.sweeper.n_trials=2",
        "hydra.sweeper.n_jobs=1",
        "hydra/launcher=basic",  # the sweeper under test; joblib's launcher has the tests above
        f"hydra.sweep.dir={sweep}",
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    res = pd.read_parquet(sweep / "results.parquet")
    assert len(res) == 2 and (res.status == "ok").all()
    assert res["network.position.gamma_w"].nunique() == 2
    assert (sweep / "optimization_results.yaml").exists()


@pytest.mark.slow
def test_a_job_that_cannot_be_built_is_a_failed_row_and_the_sweep_goes_on(tmp_path):
    # trajectory.params.period=0 used to raise ZeroDivisionError and end the whole sweep
    sweep = tmp_path / "sweep"
    # (the basic launcher: the jobs in the fly.py process, where an exception would end the sweep)
    r = _run("-m", "experiment=smoke", "controller=geometric", "trajectory.params.period=10,0",
             "hydra/launcher=basic", f"hydra.sweep.dir={sweep}", cwd=tmp_path)  # fmt: skip
    assert r.returncode == 1 and "1 of 2 jobs are {'failed': 1}" in r.stderr, r.stderr[-3000:]
    res = pd.read_parquet(sweep / "results.parquet").set_index("trajectory.params.period")
    assert res.loc[10, "status"] == "ok" and res.loc[0, "status"] == "failed"
    assert "ZeroDivisionError" in res.loc[0, "reason"] and "trajectory.params" in res.loc[0, "reason"]


@pytest.mark.slow
def test_a_failed_single_run_exits_non_zero(tmp_path):
    out = tmp_path / "run"
    r = _run("experiment=smoke", "plant.fmu=" + str(tmp_path / "missing.fmu"), f"hydra.run.dir={out}", cwd=tmp_path)
    assert r.returncode == 2 and "plant.fmu" in r.stderr + r.stdout
    assert pd.read_parquet(out / "summary.parquet").status.iloc[0] == "failed"  # the row is kept


@pytest.mark.slow
def test_a_smaller_grid_in_the_same_directory_collects_only_its_own_jobs(tmp_path):
    # four seeds, then two into the same sweep directory: jobs 2 and 3 are the first grid's, and
    # results.parquet said "collected 4 jobs" for the two-job sweep until 2026-12-25
    sweep = tmp_path / "sweep"
    base = ["-m", "experiment=smoke", "controller=geometric", "sim.duration=0.2", "sim.transient=0",
            "hydra/launcher=basic", f"hydra.sweep.dir={sweep}"]  # fmt: skip
    assert _run(*base, "sim.seed=0,1,2,3", cwd=tmp_path).returncode == 0
    r = _run(*base, "sim.seed=0,1", cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    log = r.stdout + r.stderr
    assert "collected 2 jobs" in log and "job directories ['2', '3'] are not jobs of this sweep's grid" in log
    res = pd.read_parquet(sweep / "results.parquet")
    assert sorted(res["sim.seed"]) == [0, 1] and (res["status"] == "ok").all()
    assert (sweep / "3" / "summary.parquet").is_file()  # left out of the table, not deleted


@pytest.mark.slow
def test_two_runs_started_at_once_into_one_directory_run_in_turn(tmp_path):
    # before the job directory's lock (2026-12-25) both flew at once: the later one's files replaced
    # the earlier one's without setting them aside, so one run's results were lost
    out = tmp_path / "run"
    env = {**os.environ, "PYTHONUNBUFFERED": "1", "HYDRA_FULL_ERROR": "0"}
    cmd = [sys.executable, str(FLY), "experiment=smoke", "controller=geometric", "sim.transient=0"]
    cmd.append(f"hydra.run.dir={out}")
    pipes = {"stdout": subprocess.PIPE, "stderr": subprocess.PIPE, "text": True}
    procs = [subprocess.Popen([*cmd, f"sim.duration={d}"], cwd=tmp_path, env=env, **pipes) for d in (0.4, 0.8)]
    for p in procs:
        _, err = p.communicate(timeout=600)
        assert p.returncode == 0, err[-3000:]
    flown = {}
    for d in (out, out / ".previous"):
        row = read_summary(d / "summary.parquet").iloc[0].to_dict()
        assert row["status"] == "ok" and verify_outputs(d, row) is None, d  # each a complete, unmixed set
        flown[next(o for o in row["overrides"] if o.startswith("sim.duration="))] = row["timeseries_rows"]
    assert set(flown) == {"sim.duration=0.4", "sim.duration=0.8"}  # both kept: the later run set the other aside
    assert flown["sim.duration=0.8"] > flown["sim.duration=0.4"]
