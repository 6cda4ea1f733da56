"""Closed-loop speed on the paper scenario: per-step cost split, real-time factor, batch throughput.

    python benchmarks/closed_loop.py [--duration 20] [--batches 1,100,1000] [--threads 2]

Prints two tables: (1) one vehicle at 500 Hz, wall time per control step split into controller
+ networks (+ allocation), plant (wind sampling + FMU step) and logging, and the real-time factor;
(2) vehicle-steps per second and wall time for batches of vehicles flying the same scenario
(no time series, online metrics only), the FMU stepped on ``--threads`` threads.
"""

from __future__ import annotations

import argparse
import os
import time

import torch

from quadnn.config import GustConf, WindConf
from quadnn.params import ControllerParams, NetworksParams, Vehicle
from quadnn.simulation import SimParams, fly
from quadnn.trajectory import figure8


def scenario():
    wind = WindConf(speed=8.0, turbulence="light", gust=GustConf()).model()
    return figure8(center=(0, 0, -2), size=2.0, period=10.0), wind


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=20.0, help="s of flight per run")
    ap.add_argument("--batches", default="1,100,1000")
    ap.add_argument("--threads", type=int, default=min(2, os.cpu_count() or 1))
    args = ap.parse_args()
    traj, wind = scenario()
    sim = SimParams(duration=args.duration, transient=min(5.0, args.duration / 2))
    print(f"torch {torch.__version__}, {os.cpu_count()} cores; paper scenario, {args.duration:g} s at 500 Hz")
    print("\n(1) one vehicle, one core, time series logged every step")
    print(
        f"{'controller':>10} {'ctrl+nets us':>13} {'plant us':>9} {'logging us':>11} {'total us':>9} "
        f"{'real-time factor':>17}"
    )
    torch.set_num_threads(1)
    for name in ("geometric", "adaptive"):
        r = fly(Vehicle(), ControllerParams(name=name), NetworksParams(), traj, wind, sim)
        t = r.timing.per_step_us()
        print(
            f"{name:>10} {t['controller']:>13.0f} {t['plant']:>9.0f} {t['logging']:>11.0f} {t['total']:>9.0f} "
            f"{args.duration / r.timing.total:>17.2f}"
        )
    print(f"\n(2) batches, adaptive controller, no time series, FMU on {args.threads} thread(s)")
    print(
        f"{'vehicles':>8} {'wall s':>8} {'vehicle-steps/s':>16} {'us/vehicle-step':>16} {'ctrl us/step':>13} "
        f"{'plant us/step':>14}"
    )
    for n in (int(b) for b in args.batches.split(",")):
        torch.set_num_threads(1)  # intra-op threads spin between ops and starve the FMU threads
        t0 = time.perf_counter()
        r = fly(
            Vehicle(),
            ControllerParams(),
            NetworksParams(),
            traj,
            wind,
            SimParams(**{**sim.__dict__, "log_every": 0}),
            batch=n,
            threads=args.threads if n > 1 else 1,
        )
        wall = time.perf_counter() - t0
        steps = r.timing.steps * n
        t = r.timing.per_step_us()
        print(
            f"{n:>8d} {wall:>8.1f} {steps / wall:>16.0f} {wall / steps * 1e6:>16.2f} {t['controller']:>13.0f} "
            f"{t['plant']:>14.0f}"
        )


if __name__ == "__main__":
    main()
