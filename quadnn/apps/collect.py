"""Gather a sweep directory into ``DIR/results.parquet`` and print it.

    quadnn-collect multirun/paper_wind-1a2b3c4d

Failed, diverged and missing jobs are kept and marked; safe to re-run. For sweeps over
``wind.speed`` it also writes ``DIR/rmse_vs_wind.png`` and prints the mean and spread over seeds.

Exit status: 0 when every job is ``ok`` or ``diverged``; 1 when the table holds ``failed``,
``corrupt`` or ``missing`` jobs (``--allow-failed``: 0 all the same); 2 when ``DIR`` is not a
sweep directory (nothing is written there).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from quadnn.columns import write_atomic
from quadnn.plots import rmse_vs_wind
from quadnn.sweep import aggregate, bad_jobs, collect, markdown_by_wind, status_counts, table


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep_dir", type=Path)
    ap.add_argument("--markdown", action="store_true", help="also print the summary as a Markdown table")
    ap.add_argument("--allow-failed", action="store_true", help="exit 0 even if jobs failed, are corrupt or missing")
    args = ap.parse_args(argv)
    try:
        results = collect(args.sweep_dir)
    except FileNotFoundError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    _summaries(results, args)
    bad = bad_jobs(status_counts(results))
    if bad and not args.allow_failed:
        print(f"error: {sum(bad.values())} of {len(results)} jobs are not results ({bad}); the same sweep command "
              "reruns them (--allow-failed: exit 0 all the same)", file=sys.stderr)  # fmt: skip
        return 1
    return 0


def _summaries(results: pd.DataFrame, args: argparse.Namespace) -> None:
    """Print the table and the summary the swept keys call for; write aggregates and figures."""
    print(table(results))
    print()
    print(results["status"].value_counts().to_string())
    if "choice.variant" in results and results["choice.variant"].nunique() > 1:  # experiment=compare
        _compare(results, args.sweep_dir, args.markdown)
        print(f"results: {args.sweep_dir / 'results.parquet'}")
        return
    # the swept dimension decides the summary: wind speed per controller, or activation x width
    for swept, by in (
        ("wind.speed", ["controller.name", "wind.speed"]),
        ("network.position.activation", ["network.position.activation", "network.position.hidden"]),
    ):
        if swept in results and results[swept].nunique() > 1:
            agg = aggregate(results, by)
            print()
            print(agg.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
            write_atomic(agg, args.sweep_dir / "aggregate.parquet")
            if swept == "wind.speed":
                print(f"figure: {rmse_vs_wind(results, args.sweep_dir)}")
            break
    print(f"results: {args.sweep_dir / 'results.parquet'}")


def _compare(results: pd.DataFrame, out: Path, markdown: bool) -> None:
    """experiment=compare (variant x trajectory x wind) or ablation (variant x vehicle x wind): mean
    and spread over seeds, Markdown tables of the position and attitude errors, and the figure."""

    varying = [c for c in ("trajectory.name", "choice.vehicle") if c in results and results[c].nunique() > 1]
    panel = varying[0] if varying else "trajectory.name"
    by = [panel, "choice.variant", "wind.speed"]
    agg = aggregate(results, by)
    print()
    print(agg.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    write_atomic(agg, out / "aggregate.parquet")
    if markdown:
        for metric in ("rmse_ex", "rmse_eR"):
            print(f"\n{metric}, mean (min-max) over seeds:")
            print(markdown_by_wind(results, "choice.variant", panel=panel, metric=metric))
    name = "compare.png" if panel == "trajectory.name" else "ablation.png"
    fig = rmse_vs_wind(results, out, by="choice.variant", panel=panel, name=name)
    print(f"figure: {fig}")


def cli() -> None:
    """The ``quadnn-collect`` console script."""
    sys.exit(main())


if __name__ == "__main__":
    cli()
