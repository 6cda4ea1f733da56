"""Every controller through wind that varies over the airframe: a shear layer and a gust front.

    python experiments/wind_field.py [--out results/wind_field] [--duration 25] [--seeds 0,1,2]

``experiment=shear_layer`` (a helix climbing from 1.5 to 6.5 m through the MIL-HDBK-1797 log
profile, conf/wind/shear.yaml) and ``experiment=gust_front`` (the figure eight met at 8 s by a
travelling 1-cos front with a surge and an updraft, conf/wind/front.yaml), flown by the four
controllers, each once as the field is and once with every rotor in the centre's wind (the
same flight with the field's gradient removed). Prints per scenario and controller the position
RMSE after the transient (median and range over the seeds) and the RMS of the true roll and
pitch disturbance moment ``Delta_2`` with the field and centre-only: their difference is what
the field over the airframe adds for the attitude network to learn. Writes ``summary.parquet``
and ``wind_field.png`` (each field with the path through it). docs/results.md's table and
docs/wind_field.png come from this command.
"""

from __future__ import annotations

import dataclasses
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
from quadnn.wind.field import CentreOnly

SCENARIOS = ("shear_layer", "gust_front")
CONTROLLERS = ("geometric", "geometric_integral", "adaptive", "l1")


def run_of(scenario: str, controller: str, duration: float, seed: int):
    return build(compose_config([
        f"experiment={scenario}", f"controller={controller}", f"name={controller}", f"sim.duration={duration}",
        f"sim.seed={seed}",
    ]))  # fmt: skip


def _delta2(ts: pd.DataFrame, transient: float) -> float:
    after = ts[ts["t"] >= transient]
    return float(np.sqrt((after[["Delta2_1", "Delta2_2"]].to_numpy() ** 2).sum(1).mean()))


def figure(paths: dict[str, pd.DataFrame], path: Path) -> None:
    """Left: the shear layer's wind speed over (x_1, height) with the helix; right: the front's
    surge over (x_1, t) with the figure eight's x_1(t)."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    shear = build(compose_config(["experiment=shear_layer"])).wind
    ts = paths["shear_layer"]
    x1, h = np.meshgrid(np.linspace(-2.5, 2.5, 60), np.linspace(0.05, 8.0, 80))
    pts = np.stack([x1, 0 * x1, 0.5 - h], axis=-1).reshape(1, -1, 3)
    _, field = shear.realise(0.002, [np.random.default_rng(0)])
    u = field(0.0, pts)[0, :, 0].reshape(x1.shape)
    im = axes[0].pcolormesh(x1, h, u, shading="auto", cmap="viridis")
    fig.colorbar(im, ax=axes[0], label="wind u_1 (m/s)")
    axes[0].plot(ts["x_1"], 0.5 - ts["x_3"], color="w", lw=1, label="path (adaptive)")
    axes[0].set(xlabel="x_1 (m)", ylabel="height above ground (m)", title="shear layer: log profile, 8 m/s at 20 ft")
    axes[0].legend(loc="lower right", fontsize=8)
    front = build(compose_config(["experiment=gust_front"])).wind
    ts = paths["gust_front"]
    t, x = np.meshgrid(np.linspace(0.0, ts["t"].max(), 200), np.linspace(-2.5, 2.5, 60))
    _, field = front.realise(0.002, [np.random.default_rng(0)])
    u = np.array([field(tt, np.stack([x[:, j], 0 * x[:, j], 0 * x[:, j]], -1)[None])[0, :, 0] for j, tt in
                  enumerate(t[0])]).T  # fmt: skip
    im = axes[1].pcolormesh(t, x, u, shading="auto", cmap="coolwarm")
    fig.colorbar(im, ax=axes[1], label="field u_1 (m/s), over the 4 m/s mean")
    axes[1].plot(ts["t"], ts["x_1"], color="k", lw=1, label="x_1 of the vehicle (adaptive)")
    axes[1].set(xlabel="t (s)", ylabel="x_1 (m)", title="gust front: 5 m/s surge toward -e1, 6 m/s")
    axes[1].legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    out, duration, seeds = seeded_run_args("results/wind_field")
    rows, paths = [], {}
    for scenario in SCENARIOS:
        for controller in CONTROLLERS:
            run = run_of(scenario, controller, duration, seeds[0])
            for variant, wind in (("field", run.wind), ("centre only", CentreOnly(run.wind))):
                res = fly(dataclasses.replace(run, wind=wind), batch=len(seeds), seeds=seeds, progress=True)
                d2 = [_delta2(g, run.sim.transient) for _, g in res.timeseries.groupby("vehicle")]
                rows.append(res.summary.assign(scenario=scenario, controller=controller, variant=variant,
                                               delta2_rms=d2))  # fmt: skip
                if variant == "field" and controller == "adaptive":
                    paths[scenario] = res.timeseries[res.timeseries["vehicle"] == 0]
    table = pd.concat(rows, ignore_index=True)
    write_atomic(table, out / "summary.parquet")
    figure(paths, out / "wind_field.png")
    print("| scenario | controller | RMSE (m), median (range) | centre only | Delta_2 roll/pitch (N m) | centre only |")
    print("|---|---|---|---|---|---|")
    for (scenario, controller), g in table.groupby(["scenario", "controller"], sort=False):
        f, c = g[g["variant"] == "field"], g[g["variant"] == "centre only"]
        assert (g["status"] == "ok").all(), g[["status", "reason"]]
        r = f["rmse_ex"]
        d2, d2c = f["delta2_rms"].median(), c["delta2_rms"].median()
        print(f"| {scenario} | {controller} | {r.median():.3f} ({r.min():.3f}-{r.max():.3f}) | "
              f"{c['rmse_ex'].median():.3f} | {d2:.4f} | {d2c:.4f} |")  # fmt: skip
    print(f"wrote {out / 'summary.parquet'} and {out / 'wind_field.png'}")


if __name__ == "__main__":
    main()
