"""Neural-Fly's wind-tunnel flights as a benchmark: every controller, five winds, realistic sensing.

    python experiments/neural_fly.py [--out results/neural_fly] [--seeds 5] [--workers 2]

Runs (or resumes: jobs are content-addressed) the Hydra sweep ``experiment=neural_fly`` (7
controllers x the five wind conditions of conf/tunnel/ x ``--seeds`` seeds, conf/experiment/
neural_fly.yaml says what is assumed) on the joblib launcher into ``OUT/sweep``, collects it, and
prints per controller and wind the mean position error over t >= 5 s (median over the seeds and
the range, cm) beside the EKF's position error (mm), the Markdown table of the README; writes
``OUT/neural_fly.parquet`` and ``OUT/neural_fly.png`` (the mean error per wind, one line per
controller, the seeds' range as bars; docs/neural_fly.png is a copy).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd
from scan import hydra_sweep, sweep_args

from quadnn.results import write_atomic

#: conf/tunnel/ options in the order of the paper's conditions, and their labels
WINDS = {"v0": "0", "v4_2": "4.2", "v8_5": "8.5", "v12_1": "12.1", "v8_5_sin": "8.5 + 2.4 sin t"}
VARIANTS = ("geometric", "geometric_integral", "l1", "adaptive_mlp", "adaptive_deep", "adaptive_rbf",
            "adaptive_linear")  # fmt: skip


def cell(g: pd.DataFrame) -> str:
    ok = g[g["status"] == "ok"]
    if len(ok) < len(g):
        return f"{len(g) - len(ok)} of {len(g)} {'/'.join(sorted(set(g['status']) - {'ok'}))}"
    m = 100 * ok["mean_ex"]
    return f"{m.median():.1f} ({m.min():.1f}-{m.max():.1f}) / {1000 * ok['est_rmse_x'].median():.2f}"


def figure(df: pd.DataFrame, path: Path) -> None:
    fig, ax = plt.subplots(figsize=(8, 4.5))
    xs = range(len(WINDS))
    for v in VARIANTS:
        g = df[(df["choice.variant"] == v) & (df["status"] == "ok")].groupby("choice.tunnel")["mean_ex"]
        med, lo, hi = (100 * getattr(g, f)().reindex(list(WINDS)) for f in ("median", "min", "max"))
        ax.errorbar(xs, med, yerr=[med - lo, hi - med], marker="o", capsize=3, label=v)
    ax.set_xticks(list(xs), [f"{w} m/s" for w in WINDS.values()])
    ax.set_yscale("log")
    ax.set_ylabel("mean position error (cm)")
    ax.set_title("Neural-Fly figure-eight, indoor sensing (median and range over seeds)")
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    out, seeds, workers = sweep_args("results/neural_fly")
    df = hydra_sweep("neural_fly", out, workers, f"sim.seed=range(0,{seeds})")
    write_atomic(df, out / "neural_fly.parquet")
    figure(df, out / "neural_fly.png")
    print("\nmean position error over t >= 5 s, cm: median (range) over seeds / EKF position RMSE, mm")
    print("| controller | " + " | ".join(f"{w} m/s" for w in WINDS.values()) + " |")
    print("|---|" + "---|" * len(WINDS))
    for v in VARIANTS:
        g = df[df["choice.variant"] == v]
        print(f"| {v} | " + " | ".join(cell(g[g["choice.tunnel"] == w]) for w in WINDS) + " |")
    print(f"wrote {out / 'neural_fly.parquet'} and {out / 'neural_fly.png'}")


if __name__ == "__main__":
    main()
