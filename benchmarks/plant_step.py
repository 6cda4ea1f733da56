"""Cost of one control step through quadnn.plant: C compute vs Python/ctypes overhead.

    python benchmarks/plant_step.py [--steps 20000] [--rate 500]

C compute per control step is measured by one fmi2DoStep spanning many control periods (the
call overhead is then negligible); the overhead is the per-step wall time of ``Plant.step``
minus that. Prints a table.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from quadnn.plant import Plant


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--rate", type=float, default=500.0, help="control rate, Hz")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    h = 1.0 / args.rate
    rows = []
    with Plant() as p:
        w = p.get(["omega_hover"])[0]
        omega, vw = np.full(4, w), np.array([5.0, 1.0, 0.0])
        for dt_int in (1e-3, h):
            p.params["dt_internal"] = dt_int
            best_c, best_tot, best_evaluate = np.inf, np.inf, np.inf
            for _ in range(args.repeat):
                p.reset()
                t0 = time.perf_counter()
                p.step(omega, vw, h * args.steps)  # one call: pure C compute
                best_c = min(best_c, (time.perf_counter() - t0) / args.steps)
                p.reset()
                t0 = time.perf_counter()
                for _ in range(args.steps):
                    p.step(omega, vw, h)
                best_tot = min(best_tot, (time.perf_counter() - t0) / args.steps)
                t0 = time.perf_counter()
                for _ in range(args.steps):
                    p.evaluate(omega, vw)
                best_evaluate = min(best_evaluate, (time.perf_counter() - t0) / args.steps)
            sub = int(np.ceil(h / dt_int - 1e-9))
            rows.append((dt_int, sub, best_c * 1e6, best_tot * 1e6, (best_tot - best_c) * 1e6, best_evaluate * 1e6))
    print(f"Plant.step at {args.rate:g} Hz, best of {args.repeat} x {args.steps} steps (one core)")
    print(
        f"{'dt_internal s':>14} {'substeps':>9} {'C compute us':>13} {'Plant.step us':>14} "
        f"{'overhead us':>12} {'set+get only us':>16}"
    )
    for r in rows:
        print(f"{r[0]:>14.4g} {r[1]:>9d} {r[2]:>13.2f} {r[3]:>14.2f} {r[4]:>12.2f} {r[5]:>16.2f}")


if __name__ == "__main__":
    main()
