"""The comparison on the realism axis (issue 29): every controller and architecture, ideal, indoor
and outdoor sensing, on the Iris motors.

    python experiments/compare.py [--out results/compare] [--workers 2] [--seeds 5]

Runs (or resumes: jobs are content-addressed) the Hydra sweep ``experiment=compare`` (7 variants x
figure-eight and helix x mean wind 0/4/8/12 m/s x ``--seeds`` seeds x sensing ideal/indoor/outdoor:
840 jobs; conf/experiment/compare.yaml) on the joblib launcher into ``OUT/sweep``, collects it and
prints

- the README's table: per controller, the position RMSE after 5 s (mean over seeds and both
  trajectories) at 8 and 12 m/s under each sensing preset, and the EKF's position error;
- docs/results.md's tables: the RMSE per trajectory, variant and wind, one table per preset;
- the jobs that are not ``ok``, with their reason.

Writes ``OUT/compare.parquet`` and ``OUT/compare.png`` (RMSE against wind, a panel per preset, a line
per variant, the figure-eight; docs/compare_realistic.png is a copy).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd
from scan import hydra_sweep, sweep_args

from quadnn.results import write_atomic
from quadnn.sweep import markdown_by_wind

PRESETS = ("ideal", "indoor", "outdoor")
VARIANTS = ("geometric", "geometric_integral", "l1", "adaptive_mlp", "adaptive_deep", "adaptive_rbf",
            "adaptive_linear")  # fmt: skip


def headline(df: pd.DataFrame) -> str:
    """Per variant: mean RMSE (both trajectories, all seeds) at 8 and 12 m/s per preset; EKF error."""
    lines = ["| controller | " + " | ".join(f"{w} m/s {p}" for w in (8, 12) for p in PRESETS)
             + " | EKF position error indoor / outdoor (mm) |", "|---|" + "---|" * 7]  # fmt: skip
    for v in VARIANTS:
        g = df[df["choice.variant"] == v]
        cells = []
        for w in (8, 12):
            for p in PRESETS:
                c = g[(g["wind.speed"] == w) & (g["choice.sensing"] == p)]
                ok = c[c["status"] == "ok"]["rmse_ex"]
                bad = len(c) - len(ok)
                cells.append((f"{ok.mean():.3f}" if len(ok) else "-") + (f" ({bad} div)" if bad else ""))
        est = [1000 * g[(g["choice.sensing"] == p) & (g["status"] == "ok")]["est_rmse_x"].median() for p in PRESETS[1:]]
        lines.append(f"| {v} | " + " | ".join(cells) + f" | {est[0]:.2f} / {est[1]:.1f} |")
    return "\n".join(lines)


def figure(df: pd.DataFrame, path: Path) -> None:
    ok = df[(df["status"] == "ok") & (df["trajectory.name"] == "figure8")]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5), sharey=True)
    for ax, p in zip(axes, PRESETS, strict=True):
        for v in VARIANTS:
            s = ok[(ok["choice.sensing"] == p) & (ok["choice.variant"] == v)].groupby("wind.speed")["rmse_ex"]
            mean, lo, hi = s.mean(), s.min(), s.max()
            ax.plot(mean.index, mean, marker="o", label=v)
            ax.fill_between(mean.index, lo, hi, alpha=0.15)
        ax.set_title(f"sensing={p}, Iris motors (figure-eight)")
        ax.set_xlabel("mean wind (m/s)")
        ax.set_yscale("log")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("position RMSE after 5 s (m); band: seeds' range")
    axes[-1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    out, seeds, workers = sweep_args("results/compare")
    df = hydra_sweep("compare", out, workers, f"sim.seed=range(0,{seeds})")
    write_atomic(df, out / "compare.parquet")
    figure(df, out / "compare.png")
    print("\n" + headline(df))
    for p in PRESETS:
        print(f"\nsensing={p}: position RMSE after 5 s (m), mean (min-max) over seeds")
        print(markdown_by_wind(df[df["choice.sensing"] == p], row="choice.variant", panel="trajectory.name"))
    bad = df[df["status"] != "ok"]
    print(f"\n{len(df) - len(bad)} of {len(df)} jobs ok")
    for _, r in bad.iterrows():
        print(f"- {r['choice.variant']} {r['trajectory.name']} {r['wind.speed']:g} m/s {r['choice.sensing']} "
              f"seed {r['seed']}: {r['status']} at t = {r['t_end']:.2f} s: {str(r['reason'])[:120]}")  # fmt: skip
    print(f"wrote {out / 'compare.parquet'} and {out / 'compare.png'}")


if __name__ == "__main__":
    main()
