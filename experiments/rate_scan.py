"""The commanded rate under sensing: is ``Omega_c`` still the rate of ``R_c``, and what time constant
should the measured disturbance's rate filter have?

    python experiments/rate_scan.py [--duration 10] [--out results/rate_scan]

The paper scenario (adaptive controller, seed 0) under ``sensing=ideal|indoor|outdoor``, with the
acceleration in ``dA``/``ddA`` from the velocity difference (``measured``) or from the estimate's
accelerometer (``accelerometer``), for the rate filter's time constant
(``quadnn.controllers.acceleration.RATE_FILTER``) of 5, 10, 20 (the default) and 50 ms. Prints
the relative RMS of ``Omega_c`` against the rate of the logged ``R_c`` and of ``dOmega_c`` against
the rate of ``Omega_c`` (:mod:`quadnn.consistency`), and the position RMSE; writes
``summary.parquet``. Eager backend only: the time constant is a module constant that a compiled
graph would bake in. The README's table comes from this command.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd
import torch

from quadnn.config import build, compose_config
from quadnn.consistency import domega_c_error, omega_c_error
from quadnn.controllers import acceleration
from quadnn.results import write_atomic
from quadnn.simulation import fly

FILTERS = (0.005, 0.01, 0.02, 0.05)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="results/rate_scan")
    ap.add_argument("--duration", type=float, default=10.0)
    args = ap.parse_args()
    torch.set_num_threads(1)  # one small batch: threads only cost
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    default = acceleration.RATE_FILTER
    try:
        for sensing in ("ideal", "indoor", "outdoor"):
            for mode in ("measured", "accelerometer"):
                for tau in FILTERS:
                    acceleration.RATE_FILTER = tau
                    run = build(compose_config([
                        "experiment=paper_scenario", "controller=adaptive", f"sensing={sensing}",
                        f"controller.acceleration={mode}", f"sim.duration={args.duration}", "sim.transient=2",
                    ]))  # fmt: skip
                    res = fly(run)
                    ts = res.timeseries
                    rows.append({"sensing": sensing, "acceleration": mode, "rate_filter_ms": 1e3 * tau,
                                 "omega_c_error": omega_c_error(ts), "domega_c_error": domega_c_error(ts),
                                 "rmse_ex": float(res.summary["rmse_ex"].iloc[0]),
                                 "status": res.summary["status"].iloc[0]})  # fmt: skip
                    print(rows[-1], flush=True)
    finally:
        acceleration.RATE_FILTER = default
    table = pd.DataFrame(rows)
    write_atomic(table, out / "summary.parquet")
    print("| sensing | acceleration | filter (ms) | Omega_c vs rate of R_c | dOmega_c vs rate of Omega_c | RMSE (m) |")
    print("|---|---|---|---|---|---|")
    for r in table.itertuples():
        print(f"| {r.sensing} | {r.acceleration} | {r.rate_filter_ms:g} | {r.omega_c_error:.3f} | "
              f"{r.domega_c_error:.3f} | {r.rmse_ex:.4f} |")  # fmt: skip


if __name__ == "__main__":
    main()
