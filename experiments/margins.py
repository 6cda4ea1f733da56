"""Margin maps (issue 29): per controller, the largest control latency and the largest sensor-noise
scale at which it still flies every seed with a position RMSE at most twice its own ideal one.

    python experiments/margins.py [--out results/margins] [--workers 2]

Runs (or resumes) the two bisection searches ``experiment=margins_latency`` and
``experiment=margins_noise`` (conf/experiment/: what each searches, over what, against what) on
the joblib launcher into ``OUT/latency/sweep`` and ``OUT/noise/sweep``; prints the README's table
(the margin: the largest value that passed; the bracket's other end: the smallest that failed) and
writes ``OUT/margins.parquet`` and ``OUT/margins.png`` (docs/margins.png is a copy).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd
from scan import hydra_sweep, sweep_args

from quadnn.results import write_atomic

SEARCHES = {"latency": ("margins_latency", 1000.0, "control latency (ms)"),
            "noise": ("margins_noise", 1.0, "sensor noise (x indoor)")}  # fmt: skip


def figure(m: pd.DataFrame, path: Path) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, (name, (_, unit, label)) in zip(axes, SEARCHES.items(), strict=True):
        g = m[m["search"] == name]
        y = range(len(g))
        ax.barh(list(y), unit * g["margin"], color="C0", label="largest that passed")
        ax.errorbar(unit * g["fails_at"], list(y), fmt="x", color="C3", label="smallest that failed")
        ax.set_yticks(list(y), [c.removeprefix("variant=") for c in g["cell"]])
        ax.set_xlabel(label)
        if name == "noise":
            ax.set_xscale("log")
        ax.grid(alpha=0.3, axis="x")
    axes[0].legend(fontsize=8)
    fig.suptitle("margins: every seed flies with RMSE <= 2x its ideal (paper scenario, Iris motors)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    out, seeds, workers = sweep_args("results/margins", seeds=None)
    parts = []
    for name, (experiment, _, _) in SEARCHES.items():
        (out / name).mkdir(parents=True, exist_ok=True)
        hydra_sweep(experiment, out / name, workers)
        parts.append(pd.read_parquet(out / name / "sweep" / "margins.parquet").assign(search=name))
    m = pd.concat(parts, ignore_index=True)
    write_atomic(m, out / "margins.parquet")
    figure(m, out / "margins.png")
    lat, noise = (m[m["search"] == s].set_index("cell") for s in SEARCHES)
    print("\n| controller | latency margin (ms) | fails at (ms) | noise margin (x indoor) | fails at |")
    print("|---|---|---|---|---|")
    for cell in lat.index:
        a, b = lat.loc[cell], noise.loc[cell]
        print(f"| {cell.removeprefix('variant=')} | {1000 * a['margin']:.0f} | {1000 * a['fails_at']:.0f} | "
              f"{b['margin']:.3g} | {b['fails_at']:.3g} |")  # fmt: skip
    print(f"wrote {out / 'margins.parquet'} and {out / 'margins.png'}")


if __name__ == "__main__":
    main()
