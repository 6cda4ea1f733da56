"""The bisection sweeper (quadnn/bisect.py, ``hydra/sweeper=bisect``) brackets a threshold that has a
closed form, through the real Hydra app and launcher, and resumes."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from quadnn.bisect import done, midpoint

ROOT = Path(__file__).resolve().parent.parent
M0, G, LIMIT = 4.34, 9.81, 0.05


def test_the_next_trial_halves_the_bracket_on_its_scale_and_grid():
    assert midpoint(0.0, 0.1, "linear", 0.0) == pytest.approx(0.05)
    assert midpoint(1.0, 100.0, "log", 0.0) == pytest.approx(10.0)
    assert midpoint(0.0, 0.02, "linear", 0.002) == pytest.approx(0.01)  # 5 steps of 2 ms
    assert midpoint(0.002, 0.008, "linear", 0.002) == pytest.approx(0.004)  # (1 + 4) // 2 steps
    assert done(0.004, 0.006, 0.002) and not done(0.004, 0.008, 0.002) and not done(0.0, 1e-9, 0.0)


@pytest.mark.slow  # ten 4 s hover flights through the app, twice (compiled: test_compiled's geometric artifact)
def test_the_search_brackets_the_closed_form_mass_margin_and_resumes(tmp_path):
    # level hover, aero off, the controller believing m0 = 4.34 kg: the geometric controller's offset is
    # (m - m0) g / (16 m0) (tests/test_controller_model.py), so max_ex <= 0.05 m holds up to
    # m* = m0 (1 + 0.05 x 16 / g) = 4.6939 kg; the search over [4.34, 6] in 8 halvings must bracket it
    # within (6 - 4.34) / 2^8 = 0.0065 kg (the settled offset: e^(-2.8 x 3 s) ~ 2e-4 of it left at t = 3 s)
    want = M0 * (1 + LIMIT * 16.0 / G)
    args = [sys.executable, str(ROOT / "experiments" / "fly.py"), "-m", "hydra/sweeper=bisect", "hydra/launcher=basic",
            "controller=geometric", "trajectory=hover", "wind=none", "plant.aero=false", f"controller.model.m={M0}",
            "sim.duration=4", "sim.transient=3", "sim.backend=compiled", "sim.log_every=0", "figures=false",
            "hydra.sweeper.key=vehicle.m", f"hydra.sweeper.low={M0}", "hydra.sweeper.high=6.0",
            "hydra.sweeper.iterations=8", "hydra.sweeper.seeds=1", "hydra.sweeper.metric=max_ex",
            f"hydra.sweeper.limit={LIMIT}", f"hydra.sweep.dir={tmp_path / 'sweep'}"]  # fmt: skip
    r = subprocess.run(args, cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    m = pd.read_parquet(tmp_path / "sweep" / "margins.parquet").iloc[0]
    assert m["margin"] <= want <= m["fails_at"] and m["fails_at"] - m["margin"] <= (6.0 - M0) / 2**8 + 1e-12
    trials = pd.read_parquet(tmp_path / "sweep" / "search.parquet")
    assert len(trials) == 10 and trials["pass"].iloc[0] and not trials["pass"].iloc[1]  # the two ends first
    again = subprocess.run(args, cwd=tmp_path, capture_output=True, text=True, timeout=600)
    log = again.stdout + again.stderr
    assert again.returncode == 0 and log.count("skipping") == 10  # every trial resumed, none flown again
    assert pd.read_parquet(tmp_path / "sweep" / "margins.parquet").equals(m.to_frame().T.infer_objects())
