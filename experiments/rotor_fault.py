"""A rotor fault in flight: rotor 3 drops to 70 % efficiency at 10 s on the paper scenario with lagging
motors, flown by the geometric and the adaptive controller.

    python experiments/rotor_fault.py [--out results/rotor_fault] [--duration 25] [--seeds 0,1,2]

The paper scenario (figure eight in an 8 m/s wind with light turbulence and a gust) on
``vehicle=paper_motors`` (tau = 0.05 s) with ``events=[{t: 10, set: {eta_3: 0.7}}]``. Prints the
position RMSE before (5-10 s) and after the fault (10-25 s) per controller, the same flight's
RMSE after 10 s without the fault, and their ratio (the fault's cost), median and range over the
seeds; writes ``summary.parquet`` and ``rotor_fault.png`` (position error and rotor 3's speed
against time, seed 0). The README's table and docs/rotor_fault.png come from this command.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scan import seeded_run_args

from quadnn.config import build, compose_config
from quadnn.results import write_atomic
from quadnn.simulation import fly

T_FAULT = 10.0


def run_of(controller: str, seed: int, duration: float, fault: bool = True):
    """The paper scenario (``experiment=paper_scenario``) on the lagged vehicle, with the fault or without."""
    return build(compose_config([
        "experiment=paper_scenario", f"controller={controller}", f"name={controller}", "vehicle=paper_motors",
        f"sim.duration={duration}", f"sim.seed={seed}",
        *([f"events=[{{t: {T_FAULT}, set: {{eta_3: 0.7}}}}]"] if fault else []),
    ]))  # fmt: skip


def rmse(ts: pd.DataFrame, lo: float, hi: float) -> float:
    w = ts[(ts["t"] >= lo) & (ts["t"] < hi)]
    e = np.sqrt(w["ex_1"] ** 2 + w["ex_2"] ** 2 + w["ex_3"] ** 2)
    return float(np.sqrt((e**2).mean()))


def main() -> None:
    out, duration, seeds = seeded_run_args("results/rotor_fault")
    rows, series = [], {}
    first = seeds[0]
    for controller in ("geometric", "adaptive"):
        for seed in seeds:
            faulty = fly(run_of(controller, seed, duration), progress=True)
            healthy = fly(run_of(controller, seed, duration, fault=False), progress=True)
            ts, ts0 = faulty.timeseries, healthy.timeseries
            rows.append({"controller": controller, "seed": seed, "status": faulty.summary["status"].iloc[0],
                         "rmse_before": rmse(ts, 5.0, T_FAULT), "rmse_after": rmse(ts, T_FAULT, duration),
                         "rmse_after_no_fault": rmse(ts0, T_FAULT, duration)})  # fmt: skip
            if seed == first:
                series[controller] = (ts, ts0)
    table = pd.DataFrame(rows)
    table["fault_cost"] = table["rmse_after"] / table["rmse_after_no_fault"]
    write_atomic(table, out / "summary.parquet")
    agg = table.groupby("controller", sort=False).agg(
        rmse_before=("rmse_before", "median"), rmse_after=("rmse_after", "median"),
        rmse_after_no_fault=("rmse_after_no_fault", "median"), fault_cost=("fault_cost", "median"),
        fault_cost_min=("fault_cost", "min"), fault_cost_max=("fault_cost", "max"),
        ok=("status", lambda s: f"{(s == 'ok').sum()}/{len(s)}"))  # fmt: skip
    print(agg.to_string(float_format=lambda v: f"{v:.4f}"))
    fig, ax = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    for (name, (ts, ts0)), color in zip(series.items(), ("C0", "C1"), strict=True):
        err = np.sqrt(ts["ex_1"] ** 2 + ts["ex_2"] ** 2 + ts["ex_3"] ** 2)
        err0 = np.sqrt(ts0["ex_1"] ** 2 + ts0["ex_2"] ** 2 + ts0["ex_3"] ** 2)
        ax[0].plot(ts["t"], err, lw=1, color=color, label=f"{name}, rotor fault")
        ax[0].plot(ts0["t"], err0, lw=0.8, ls="--", color=color, label=f"{name}, no fault")
        ax[1].plot(ts["t"], ts["omega_r_3"], lw=0.8, color=color, label=f"{name}: rotor 3 speed")
    for a in ax:
        a.axvline(T_FAULT, color="k", ls=":", lw=1)
    ax[0].set_ylabel("|x - x_d| (m)")
    ax[0].legend(fontsize=8, ncol=2)
    ax[0].set_title("rotor 3 at 70 % efficiency from t = 10 s (paper scenario, tau = 0.05 s motors)")
    ax[1].set_ylabel("omega_r_3 (rad/s)")
    ax[1].set_xlabel("t (s)")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "rotor_fault.png", dpi=110)
    print(f"wrote {out / 'summary.parquet'} and {out / 'rotor_fault.png'}")


if __name__ == "__main__":
    main()
