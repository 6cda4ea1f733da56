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
