"""Cost of the paper scenario's wind (Dryden turbulence + gust + mean wind) per vehicle-step.

    python benchmarks/wind_window.py [--batches 1000,5000] [--periods 2000]

The native loop draws the wind a window of periods ahead (``quadnn.compiled.native_loop.WindAhead``, in
Python and numpy): each vehicle's Dryden noise comes from its own generator, so a refill is one
``standard_normal`` call per vehicle, then the filter's recursion for the batch. This times those
windows alone, as a flight of ``B`` vehicles in one process meets them (window
``2**18 // B`` periods), best of ``--repeat``. Prints one table.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from quadnn.compiled.native_loop import WINDOW
from quadnn.config import Config, GustConf, TrajectoryConf, WindConf, build
from quadnn.params import SimParams
from quadnn.wind import wind_window


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--batches", default="1000,5000")
    ap.add_argument("--periods", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    run = build(  # the paper scenario's wind (benchmarks/closed_loop.py)
        Config(
            wind=WindConf(speed=8.0, turbulence="light", gust=GustConf()),
            trajectory=TrajectoryConf("figure8", {"center": [0, 0, -2], "size": 2.0, "period": 10.0}),
            sim=SimParams(duration=20.0, transient=5.0),
        )
    )
    dt = 1.0 / run.sim.rate  # s (Flight.dt)
    print(f"paper scenario's wind, {args.periods} periods at {1 / dt:g} Hz, best of {args.repeat}")
    print(f"{'vehicles':>8} {'window':>7} {'wall s':>8} {'us/vehicle-step':>16}")
    for B in (int(b) for b in args.batches.split(",")):
        n = max(1, min(WINDOW, 2**18 // B))  # NativeLoop.window
        best = np.inf
        for _ in range(args.repeat):
            sampler = run.wind.sampler(dt, [np.random.default_rng(i) for i in range(B)])
            t0 = time.perf_counter()
            for k0 in range(0, args.periods, n):
                wind_window(sampler, (k0 + np.arange(min(n, args.periods - k0))) * dt)
            best = min(best, time.perf_counter() - t0)
        print(f"{B:>8d} {n:>7d} {best:>8.2f} {best / (args.periods * B) * 1e6:>16.3f}")


if __name__ == "__main__":
    main()
