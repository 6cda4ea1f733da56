"""The robustness grid of docs/results.md ("Robust where the baseline flies"; issue 11).

    python experiments/robustness.py [--out results/robustness] [--workers 2] [--seeds 3] [--quick]

Cells: vehicle mass 0.7x, 1x, 1.3x of the paper vehicle (the controller knows the mass: gains
per kg) x mean wind {0, 4, 8, 11, 14} m/s x Dryden turbulence {none, light, moderate, severe} x
trajectory {figure8, helix, fast_circle}; 3 turbulence seeds per cell, flown as one batch, for
the geometric and the adaptive controller (defaults otherwise: compiled backend, 25 s, metrics
after 5 s). Each cell is the composed Hydra config (conf/) with its overrides, so a cell is
reproduced by ``quadnn-fly`` with the same overrides. Writes ``robustness.parquet`` (one row per
controller, cell and seed) and prints the summary and the cells the adaptive controller loses.
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pandas as pd

MASSES = (0.7, 1.0, 1.3)
SPEEDS = (0.0, 4.0, 8.0, 11.0, 14.0)
TURBULENCE = ("none", "light", "moderate", "severe")
TRAJECTORIES = ("figure8", "helix", "fast_circle")
CONTROLLERS = ("geometric", "adaptive")


def cells(quick: bool) -> list[tuple]:
    if quick:  # the corners: lightest and heaviest, calm and strongest wind, none and severe
        return list(itertools.product((0.7, 1.3), (0.0, 14.0), ("none", "severe"), TRAJECTORIES))
    return list(itertools.product(MASSES, SPEEDS, TURBULENCE, TRAJECTORIES))


def fly_cell(job: tuple) -> list[dict]:
    """Both controllers on one cell, ``n_seeds`` seeds each: one row per controller and seed."""
    (mass, speed, turb, traj), n_seeds = job
    import torch
    from hydra import compose, initialize_config_dir

    from quadnn.conf import CONF_DIR
    from quadnn.config import build, register
    from quadnn.params import Vehicle
    from quadnn.simulation import fly

    torch.set_num_threads(1)
    register()  # the structured schema (config_schema) the configs extend
    rows = []
    for ctrl in CONTROLLERS:
        overrides = [
            f"controller={ctrl}", f"trajectory={traj}", "wind=turbulent", f"wind.speed={speed:g}",
            f"wind.turbulence={turb}", f"vehicle.m={Vehicle().m * mass:.6g}", "sim.backend=compiled", "sim.log_every=0",
        ]  # fmt: skip
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            cfg = compose("config", overrides=overrides)
        s = fly(build(cfg), batch=n_seeds, seeds=list(range(n_seeds))).summary
        for seed, r in zip(range(n_seeds), s.itertuples(), strict=True):
            rows.append(dict(mass=mass, speed=speed, turbulence=turb, trajectory=traj, controller=ctrl, seed=seed,
                             status=r.status, rmse_ex=r.rmse_ex, saturation_share=r.saturation_share))  # fmt: skip
    return rows


def per_cell(df: pd.DataFrame) -> pd.DataFrame:
    """One row per cell: each controller's mean RMSE over seeds and whether any seed diverged."""
    key = ["mass", "speed", "turbulence", "trajectory"]
    g = df.assign(div=df.status != "ok").groupby(key + ["controller"])
    out = pd.DataFrame({"rmse": g.rmse_ex.mean(), "div": g["div"].any()}).unstack("controller")
    out.columns = [f"{a}_{c}" for a, c in out.columns]
    return out


def summarise(df: pd.DataFrame) -> str:
    """Per cell: does either controller diverge (any seed), and is the adaptive's mean RMSE over
    seeds at most the geometric's (cells where both fly every seed)."""
    c = per_cell(df)
    both = ~c.div_geometric & ~c.div_adaptive
    wins = both & (c.rmse_adaptive <= c.rmse_geometric)
    ratio = c.rmse_adaptive / c.rmse_geometric
    lines = [
        f"cells: {len(c)}; geometric flies every seed in {int((~c.div_geometric).sum())}, "
        f"adaptive in {int((~c.div_adaptive).sum())}",
        f"adaptive diverges where the geometric flies: {int((c.div_adaptive & ~c.div_geometric).sum())} cells",
        f"adaptive RMSE <= geometric (mean over seeds, cells where both fly): {int(wins.sum())} of "
        f"{int(both.sum())} ({wins.sum() / max(both.sum(), 1):.1%})",
        f"ratio adaptive / geometric over those cells: median {ratio[both].median():.2f}, "
        f"min {ratio[both].min():.2f}, max {ratio[both].max():.2f}",
        "",
        "| mass | wind (m/s) | turbulence | trajectory | geometric (m) | adaptive (m) | ratio |",
        "|---|---|---|---|---|---|---|",
    ]
    for k, r in c[both & ~wins].iterrows():
        lines.append(
            f"| {k[0]:g}x | {k[1]:g} | {k[2]} | {k[3]} | {r.rmse_geometric:.3f} | {r.rmse_adaptive:.3f} | "
            f"{r.rmse_adaptive / r.rmse_geometric:.2f} |"
        )
    for k, r in c[c.div_adaptive & ~c.div_geometric].iterrows():
        lines.append(f"| {k[0]:g}x | {k[1]:g} | {k[2]} | {k[3]} | {r.rmse_geometric:.3f} | diverges | - |")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("results/robustness"))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="the 24 corner cells only")
    args = ap.parse_args()
    jobs = [(c, args.seeds) for c in cells(args.quick)]
    t0 = time.perf_counter()
    rows = fly_cell(jobs[0])  # here first: it compiles both control periods into the cache for the workers
    with ProcessPoolExecutor(args.workers) as pool:
        for i, r in enumerate(pool.map(fly_cell, jobs[1:]), 2):
            rows += r
            if i % 10 == 0 or i == len(jobs):
                print(f"robustness: {i}/{len(jobs)} cells, {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    df = pd.DataFrame(rows)
    args.out.mkdir(parents=True, exist_ok=True)
    df.to_parquet(args.out / "robustness.parquet")
    print(summarise(df))
    print(f"\nresults: {args.out / 'robustness.parquet'} ({time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
