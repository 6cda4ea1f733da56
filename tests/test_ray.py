"""Hydra's Ray launcher on a local Ray instance (the ``[ray]`` extra, installed with constraints-ray.txt).

Marked ``ray``: ``make test-ray`` (called by .ci/run) sets up ``.venv-ray`` with the extra and runs
it; in an environment without the extra it is skipped.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

FLY = Path(__file__).resolve().parent.parent / "experiments" / "fly.py"
pytestmark = [pytest.mark.ray, pytest.mark.slow]


def test_a_two_job_sweep_on_a_local_ray_instance(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_ray_launcher", reason="the [ray] extra is not installed (make test-ray)")
    sweep = tmp_path / "sweep"
    args = ["-m", "experiment=smoke", "hydra/launcher=ray", "sim.seed=0,1", f"hydra.sweep.dir={sweep}"]
    env = {**os.environ, "PYTHONUNBUFFERED": "1", "RAY_DEDUP_LOGS": "0"}
    r = subprocess.run([sys.executable, str(FLY), *args], cwd=tmp_path, env=env, capture_output=True, text=True,
                       timeout=600)  # fmt: skip
    assert r.returncode == 0, r.stderr[-3000:]
    out = r.stdout + r.stderr
    assert "Started a local Ray instance" in out and out.count("(_run_job pid=") >= 2  # jobs ran in Ray workers
    res = pd.read_parquet(sweep / "results.parquet")
    assert sorted(res["sim.seed"]) == [0, 1] and (res["status"] == "ok").all()
