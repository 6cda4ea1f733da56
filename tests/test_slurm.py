"""Hydra's Slurm launcher (submitit) against a real single-node Slurm cluster started on this machine.

Marked ``slurm`` (run by ``make test`` and so by .ci/run): the fixture finds or installs Debian's
``slurmctld``, ``slurmd``, ``slurm-client`` and ``munge`` (as root, with apt-get), starts the
daemons with every file under a temporary directory (tests/slurm_cluster.py), and stops them
afterwards. Where they cannot be installed (not root, no apt), the test is skipped with the reason.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import slurm_cluster

FLY = Path(__file__).resolve().parent.parent / "experiments" / "fly.py"
pytestmark = [pytest.mark.slurm, pytest.mark.slow]


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    if not slurm_cluster.ensure_installed():
        pytest.skip("Slurm and munge are not installed and cannot be (needs root and apt-get)")
    d = tmp_path_factory.mktemp("slurm")
    env = slurm_cluster.start(d)
    try:
        yield env
    finally:
        slurm_cluster.stop(d)


def test_a_four_job_sweep_runs_as_slurm_jobs_and_is_collected(cluster, tmp_path):
    sweep = tmp_path / "sweep"
    env = {**os.environ, **cluster, "PYTHONUNBUFFERED": "1"}
    args = ["-m", "experiment=smoke", "hydra/launcher=slurm", "hydra.launcher.partition=debug",
            "hydra.launcher.mem_gb=1", "hydra.launcher.timeout_min=10", "sim.seed=0,1,2,3",
            f"hydra.sweep.dir={sweep}"]  # fmt: skip
    r = subprocess.run([sys.executable, str(FLY), *args], cwd=tmp_path, env=env, capture_output=True, text=True,
                       timeout=600)  # fmt: skip
    assert r.returncode == 0, r.stderr[-3000:]
    res = pd.read_parquet(sweep / "results.parquet")
    assert sorted(res["sim.seed"]) == [0, 1, 2, 3] and (res["status"] == "ok").all()
    # each job was a task of one Slurm array job, and Slurm saw it complete
    tasks = sorted(p.name for p in (sweep / ".submitit").iterdir() if p.is_dir() and "_" in p.name)
    array = tasks[0].split("_")[0]
    assert tasks == [f"{array}_{i}" for i in range(4)]
    show = subprocess.run(["scontrol", "show", "job", array], env=env, capture_output=True, text=True).stdout
    assert show.count("JobState=COMPLETED") == 4 and show.count(f"ArrayJobId={array}") == 4


def test_the_realistic_comparison_and_a_margin_search_run_on_slurm(cluster, tmp_path):
    # issue 29: experiment=compare's realistic presets (Iris motors, indoor and outdoor sensing with the
    # EKF) through the same command on the Slurm launcher, cut to 4 short jobs; and the bisection sweeper
    # (experiment=margins_latency, one controller, one seed, one halving) launching its rounds there
    env = {**os.environ, **cluster, "PYTHONUNBUFFERED": "1"}
    slurm = ["hydra/launcher=slurm", "hydra.launcher.partition=debug", "hydra.launcher.mem_gb=2",
             "hydra.launcher.timeout_min=10", "sim.duration=2", "sim.transient=1", "sim.backend=eager"]  # fmt: skip
    runs = {
        # (not L1: on these motors its seed 0 diverges within 0.5 s at 8 m/s, before any estimate metric)
        "compare": ["experiment=compare", "variant=geometric,adaptive_mlp", "trajectory=figure8", "wind.speed=8",
                    "sim.seed=0", "sensing=indoor,outdoor"],
        "margins": ["experiment=margins_latency", "hydra.sweeper.params.variant=geometric", "hydra.sweeper.seeds=1",
                    "hydra.sweeper.iterations=1", "hydra.sweeper.high=0.02"],
    }  # fmt: skip
    for name, over in runs.items():
        sweep = tmp_path / name
        r = subprocess.run([sys.executable, str(FLY), "-m", *over, *slurm, f"hydra.sweep.dir={sweep}"], cwd=tmp_path,
                           env=env, capture_output=True, text=True, timeout=900)  # fmt: skip
        assert r.returncode == 0, r.stderr[-3000:]
        res = pd.read_parquet(sweep / "results.parquet")
        # compare: 2 x 2 jobs; margins: the baseline, the two ends and (if the high end fails) one halving
        assert len(res) == 4 if name == "compare" else 3 <= len(res) <= 4
        assert (res["status"] != "failed").all(), res[["status", "reason"]]
        assert (res["vehicle.tau_up"] == 0.0125).all()  # the Iris motors in every job
    cmp = pd.read_parquet(tmp_path / "compare" / "results.parquet")
    assert sorted(cmp["choice.sensing"]) == ["indoor", "indoor", "outdoor", "outdoor"]
    assert (cmp["status"] == "ok").all() and (cmp["est_rmse_x"] > 0).all()  # the EKF flew; its error is in the rows
    m = pd.read_parquet(tmp_path / "margins" / "margins.parquet").iloc[0]
    assert m["margin"] in (0.0, 0.01, 0.02) and (m["fails_at"] > m["margin"] or pd.isna(m["fails_at"]))
