"""The paper's wind-rejection scenario with both controllers, side by side (the README's main job).

    quadnn-paper [--out results/paper] [overrides ...]      (or python experiments/paper.py)

Composes the package's ``conf/`` with ``experiment=paper_scenario`` (figure-eight, 25 s, 8 m/s mean wind,
light Dryden turbulence, a 3 m/s cross gust at 12 s) once with ``controller=geometric`` and once
with ``controller=adaptive``; extra Hydra overrides apply to both (e.g. ``wind.speed=12``).
Prints the side-by-side table and writes ``summary.parquet``, one ``timeseries_<controller>.parquet``
each, ``figures/`` per controller and ``comparison.png``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # idle BLAS threads spin and steal the cores

import argparse
import sys
from pathlib import Path

import pandas as pd
import torch
from omegaconf import DictConfig

from quadnn import config as qconfig
from quadnn.params import ConfigError
from quadnn.plots import comparison_figures
from quadnn.results import run_flight, write_atomic
from quadnn.status import Status

CONTROLLERS = ("geometric", "adaptive")
SHOW = ["rmse_ex", "max_ex", "rmse_eR", "max_eR", "rmse_ex_all", "saturation_share", "final_norm_W1",
        "final_norm_W2", "real_time_factor", "status", "wall_time"]  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("results") / "paper")
    ap.add_argument("--quiet", action="store_true", help="no progress bars")
    ap.add_argument("overrides", nargs="*", help="Hydra overrides applied to both runs")
    args = ap.parse_args(argv)

    torch.set_num_threads(1)
    try:
        runs = _compose(args.overrides)  # both validated before either flies
    except ConfigError as exc:
        print(f"invalid configuration: {exc}", file=sys.stderr)
        return 2
    rows, series = [], {}
    for job, (name, (cfg, run)) in enumerate(runs.items()):
        print(f"flying {name} ({run.sim.duration:g} s at {run.sim.rate:g} Hz) ...", flush=True)
        out = args.out / name
        row = run_flight(cfg, out, progress=not args.quiet, overrides=list(args.overrides),
                         choices={"controller": name}, run=run, ids={"sweep": args.out.name, "job": job})  # fmt: skip
        rows.append(row)
        if (out / "timeseries.parquet").exists():
            series[name] = pd.read_parquet(out / "timeseries.parquet")
            write_atomic(series[name], args.out / f"timeseries_{name}.parquet")
    summary = pd.concat(rows, ignore_index=True)
    write_atomic(summary, args.out / "summary.parquet")
    adaptive = runs["adaptive"][1]
    _report(summary, adaptive.cfg.wind.speed, adaptive.sim.transient)
    if series:
        comparison_figures(series, args.out / "figures", transient=adaptive.sim.transient)
    print(f"\ntables: {args.out}/summary.parquet, {args.out}/timeseries_*.parquet")
    print(f"figures: {args.out}/figures/comparison.png, {args.out}/<controller>/figures/*.png")
    return 0 if (summary["status"] == Status.OK).all() else 1


def _compose(overrides: list[str]) -> dict[str, tuple[DictConfig, qconfig.Run]]:
    """The paper scenario for each controller, composed and validated (ConfigError if not)."""
    out = {}
    for name in CONTROLLERS:
        cfg = qconfig.compose_config(["experiment=paper_scenario", f"controller={name}", f"name=paper_{name}",
                                      *overrides])  # fmt: skip
        out[name] = (cfg, qconfig.build(cfg))
    return out


def _report(summary: pd.DataFrame, wind_speed: float, transient: float) -> None:
    """The side-by-side table and the RMSE ratio."""
    table = summary.set_index("controller.name")[[c for c in SHOW if c in summary]].T
    print(
        f"\nPaper scenario: figure-eight in {wind_speed:g} m/s wind + light turbulence + gust; "
        f"metrics after the first {transient:g} s"
    )
    print(table.to_string(float_format=lambda v: f"{v:.4g}"))
    if (summary["status"] == Status.OK).all():
        rmse = summary.set_index("controller.name")["rmse_ex"]
        print(f"\nadaptive / geometric position RMSE: {rmse['adaptive'] / rmse['geometric']:.3f}")


def cli() -> None:
    """The ``quadnn-paper`` console script."""
    sys.exit(main())


if __name__ == "__main__":
    cli()
