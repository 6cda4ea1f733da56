"""One row of the scan tables of docs/choices.md (gain_scan.py, option_scan.py), and the command
line the realism experiments share (sensing.py, rotor_fault.py, wind_field.py), and the Hydra
sweep the benchmark experiments run (compare.py, neural_fly.py).

The paper scenario (figure-eight, light turbulence, cross gust, 25 s), compiled backend, three
turbulence seeds flown as one batch per cell: the mean position RMSE after 5 s at 4, 8 and 12 m/s,
or ``div`` when a seed diverged.
"""

from __future__ import annotations

import argparse
import itertools
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from quadnn.config import Config, GustConf, TrajectoryConf, WindConf, build
from quadnn.params import SimParams
from quadnn.simulation import fly
from quadnn.sweep import collect

SPEEDS = (4.0, 8.0, 12.0)


def gain_grid(doc: str, gamma_w: str, kappa: str) -> Iterator[tuple[float, float]]:
    """``(gamma_w, kappa)`` over the grid of ``--gamma-w`` and ``--kappa`` (comma lists; defaults
    given), the command line of the gain scans."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gamma-w", default=gamma_w)
    ap.add_argument("--kappa", default=kappa)
    args = ap.parse_args()
    return itertools.product(map(float, args.gamma_w.split(",")), map(float, args.kappa.split(",")))


def seeded_run_args(out: str) -> tuple[Path, float, list[int]]:
    """``--out`` (created; default ``out``), ``--duration`` s (25) and ``--seeds`` (``0,1,2``) of an
    experiment script: ``(out, duration, seeds)``."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=out)
    ap.add_argument("--duration", type=float, default=25.0)
    ap.add_argument("--seeds", default="0,1,2")
    args = ap.parse_args()
    path = Path(args.out)
    path.mkdir(parents=True, exist_ok=True)
    return path, args.duration, [int(s) for s in args.seeds.split(",")]


def header(label: str) -> str:
    return f"| {label} | " + " | ".join(f"{v:g} m/s" for v in SPEEDS) + " |\n|" + "---|" * (len(SPEEDS) + 1)


def row(label: str, **parts: Any) -> str:
    """The Markdown row for the config parts ``parts`` (e.g. ``controller=...``, ``network=...``)."""
    sim = SimParams(duration=25, transient=5, log_every=0, backend="compiled")
    traj = TrajectoryConf("figure8", {"center": [0, 0, -2], "size": 2.0, "period": 10.0})
    cells = []
    for speed in SPEEDS:
        cfg = Config(wind=WindConf(speed=speed, turbulence="light", gust=GustConf()), trajectory=traj, sim=sim, **parts)
        s = fly(build(cfg), batch=3, seeds=[0, 1, 2]).summary
        cells.append(f"{s.rmse_ex.mean():.3f}" if (s.status == "ok").all() else "div")
    return f"| {label} | " + " | ".join(cells) + " |"


def hydra_sweep(experiment: str, out: Path, workers: int, *overrides: str):
    """``quadnn-fly -m experiment=<experiment> <overrides>`` into ``out/sweep`` on the joblib launcher
    with ``workers`` jobs at a time (resumed: complete jobs are skipped), collected: the results table."""
    cmd = [sys.executable, str(Path(__file__).resolve().parent / "fly.py"), "--allow-failed", "-m",
           f"experiment={experiment}", *overrides, f"hydra.sweep.dir={out / 'sweep'}",
           f"hydra.launcher.n_jobs={workers}"]  # fmt: skip
    print("running:", " ".join(cmd[1:]), flush=True)
    subprocess.run(cmd, check=True)
    return collect(out / "sweep")


def sweep_args(out: str, seeds: int | None = 5) -> tuple[Path, int, int]:
    """``--out`` (created; default ``out``), ``--seeds`` (``seeds``; None: no such option) and
    ``--workers`` (2) of a benchmark experiment: ``(out, seeds, workers)``."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=out)
    if seeds is not None:
        ap.add_argument("--seeds", type=int, default=seeds)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    path = Path(args.out)
    path.mkdir(parents=True, exist_ok=True)
    return path, getattr(args, "seeds", 0), args.workers
