"""Gather a sweep directory into ``DIR/results.parquet`` and print it.

    python experiments/collect.py multirun/paper_wind-1a2b3c4d

Failed, diverged and missing jobs are kept and marked; safe to re-run. For sweeps over
``wind.speed`` it also writes ``DIR/rmse_vs_wind.png`` and prints the mean and spread over seeds.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from quadnn.sweep import aggregate, collect, table  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep_dir", type=Path)
    args = ap.parse_args(argv)
    try:
        results = collect(args.sweep_dir)
    except FileNotFoundError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(table(results))
    print()
    print(results["status"].value_counts().to_string())
    if "wind.speed" in results and results["wind.speed"].nunique() > 1:
        from quadnn.plots import rmse_vs_wind

        agg = aggregate(results, ["controller.name", "wind.speed"])
        print()
        print(agg.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
        agg.to_parquet(args.sweep_dir / "aggregate.parquet", index=False)
        print(f"figure: {rmse_vs_wind(results, args.sweep_dir)}")
    elif "network.position.activation" in results and results["network.position.activation"].nunique() > 1:
        agg = aggregate(results, ["network.position.activation", "network.position.hidden"])
        print()
        print(agg.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
        agg.to_parquet(args.sweep_dir / "aggregate.parquet", index=False)
    print(f"results: {args.sweep_dir / 'results.parquet'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
