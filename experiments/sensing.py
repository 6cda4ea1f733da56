"""The paper scenario through sensors: the ideal world, indoors and outdoors, by the geometric and
the adaptive controller.

    python experiments/sensing.py [--out results/sensing] [--duration 25] [--seeds 0,1,2]

The paper scenario (``experiment=paper_scenario``: figure eight, 8 m/s wind, light turbulence, a
gust) under ``sensing=ideal``, ``indoor`` (ADIS16448 IMU + motion capture, EKF, 2 ms delay) and
``outdoor`` (ADIS16448 + RTK GNSS at 10 Hz with 100 ms latency, EKF, 4 ms delay). Prints per
preset and controller the position RMSE after the transient (median and range over the seeds)
beside the estimator's position and attitude RMSE and mean NEES (9 degrees of freedom: 9 if the
filter is consistent); writes ``summary.parquet`` and ``sensing.png`` (true, measured and
estimated position and roll against time, outdoors, adaptive, first seed). The README's table and
docs/sensing.png come from this command.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scan import seeded_run_args

from quadnn.config import build, compose_config
from quadnn.results import write_atomic
from quadnn.simulation import fly
from quadnn.so3 import rotmat_to_euler

PRESETS = ("ideal", "indoor", "outdoor")
CONTROLLERS = ("geometric", "adaptive")


def run_of(sensing: str, controller: str, duration: float, seed: int):
    return build(compose_config([
        "experiment=paper_scenario", f"controller={controller}", f"name={controller}", f"sensing={sensing}",
        f"sim.duration={duration}", f"sim.seed={seed}",
    ]))  # fmt: skip


def figure(ts: pd.DataFrame, path: Path) -> None:
    import torch

    t = ts["t"].to_numpy()
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for ax, i in zip(axes[:2], "12", strict=True):
        x = ts[f"x_{i}"].to_numpy()
        ax.plot(t, ts[f"fix_x_{i}"].to_numpy() - x, ".", ms=1.5, color="0.6", label="fix - true (measured)")
        ax.plot(t, ts[f"est_ex_{i}"].to_numpy(), lw=1, label="estimate - true")
        ax.set_ylabel(f"x_{i} error (m)")
    R = torch.from_numpy(ts[[f"R_{a}{b}" for a in "123" for b in "123"]].to_numpy().reshape(-1, 3, 3))
    roll = np.degrees(rotmat_to_euler(R)[:, 0].numpy())
    axes[2].plot(t, roll, lw=1, color="k", label="true roll")
    axes[2].plot(t, roll + np.degrees(ts["est_eR_1"].to_numpy()), lw=0.8, ls="--", label="estimated (approx.)")
    axes[2].set_ylabel("roll (deg)")
    axes[2].set_xlabel("t (s)")
    for ax in axes:
        ax.legend(loc="upper right", fontsize=7)
        ax.grid(alpha=0.3)
    axes[0].set_title("outdoor sensing (RTK GNSS 10 Hz, 100 ms; EKF), adaptive controller")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    out, duration, seeds = seeded_run_args("results/sensing")
    rows = []
    for sensing in PRESETS:
        for controller in CONTROLLERS:
            res = fly(run_of(sensing, controller, duration, seeds[0]), batch=len(seeds), seeds=seeds,
                      progress=True)  # fmt: skip
            rows.append(res.summary.assign(sensing=sensing, controller=controller))
            if sensing == "outdoor" and controller == "adaptive":
                figure(res.timeseries[res.timeseries["vehicle"] == 0], out / "sensing.png")
    table = pd.concat(rows, ignore_index=True)
    write_atomic(table, out / "summary.parquet")
    print("| sensing | controller | RMSE (m), median (range) | estimate RMSE x (mm) | attitude (mrad) | NEES |")
    print("|---|---|---|---|---|---|")
    for (sensing, controller), g in table.groupby(["sensing", "controller"], sort=False):
        r = g["rmse_ex"]
        est = "-" if sensing == "ideal" else f"{1e3 * g['est_rmse_x'].median():.2f}"
        att = "-" if sensing == "ideal" else f"{1e3 * g['est_rmse_R'].median():.2f}"
        nees = "-" if sensing == "ideal" else f"{g['est_nees_mean'].median():.1f}"
        print(f"| {sensing} | {controller} | {r.median():.3f} ({r.min():.3f}-{r.max():.3f}) | {est} | {att} | {nees} |")
    print(f"wrote {out / 'summary.parquet'} and {out / 'sensing.png'}")


if __name__ == "__main__":
    main()
