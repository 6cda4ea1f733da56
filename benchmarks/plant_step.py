"""Cost of one control step through quadnn.plant: C compute vs Python/ctypes overhead.

    python benchmarks/plant_step.py [--steps 20000] [--rate 500]

C compute per control step is measured by one fmi2DoStep spanning many control periods (the
call overhead is then negligible); the overhead is the per-step wall time of ``Plant.step``
minus that. Prints a table; then (2) ``BatchPlant.step`` per vehicle-step for ``--batch``
vehicles, states only, with the FMU's lane kernel (eight vehicles per call, fmu/src/lanes.c) and
with one ``fmi2DoStep`` per vehicle, from the same start (hover thrust, 5 m/s wind, 100 steps);
and the lane kernel alone on states already in structure-of-arrays form (benchmarks/lanes_kernel.c,
built here with the FMU's flags: what the batch step's FMI calls and gathering add is the rest).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from quadnn.plant import BatchPlant, Plant


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--rate", type=float, default=500.0, help="control rate, Hz")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--batch", type=int, default=1000, help="vehicles for table (2)")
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
    batch(args.batch, h, args.repeat)


def batch(n: int, h: float, repeat: int, steps: int = 100) -> None:
    """Table (2): the lane kernel against one fmi2DoStep per vehicle, best of ``repeat``."""
    with BatchPlant(n) as bp:
        bp.diagnostics = False
        w = bp.plants[0].get(["omega_hover"])[0]
        omega, vw = np.full((n, 4), w), np.tile([5.0, 1.0, 0.0], (n, 1))
        best = {}
        for lanes in (False, True):
            bp.lanes = lanes
            for _ in range(repeat):
                bp.reset()
                t0 = time.perf_counter()
                for _ in range(steps):
                    bp.step(omega, vw, h)
                best[lanes] = min(best.get(lanes, np.inf), (time.perf_counter() - t0) / steps / n)
        bp.lanes = True
        isa = bp.isa
    print(f"\n(2) BatchPlant.step, {n} vehicles, states only, best of {repeat} x {steps} steps (one core)")
    print(f"{'path':>28} {'us/vehicle-step':>16}")
    print(f"{'one fmi2DoStep per vehicle':>28} {best[False] * 1e6:>16.2f}")
    print(f"{'lane kernel, ' + isa:>28} {best[True] * 1e6:>16.2f}")
    print(f"{'speed-up':>28} {best[False] / best[True]:>16.2f}")
    root = Path(__file__).resolve().parents[1]
    sys.path.insert(0, str(root / "fmu"))
    import build  # fmu/build.py: the FMU's compiler flags

    with tempfile.TemporaryDirectory() as tmp:
        exe = Path(tmp) / "lanes_kernel"
        build.build_driver(exe, root / "benchmarks" / "lanes_kernel.c")
        out = subprocess.run([str(exe), str(n), str(steps), str(repeat)], capture_output=True, text=True, check=True)
    print(f"{'kernel alone (SoA, no FMI)':>28} {float(out.stdout):>16.2f}")


if __name__ == "__main__":
    main()
