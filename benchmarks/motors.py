"""What the motor model costs: instant rotors (the defaults) against motor lag, paired in one sitting.

    python benchmarks/motors.py [--repeat 5] [--duration 5] [--batches 1000,10000]

Prints one table: per vehicle-step time of (1) one vehicle flying the paper scenario on the compiled
backend with the C loop and its time series logged, and (2) ``BatchPlant.step`` (the lane kernel,
states only) for each batch size, each with the ``paper`` vehicle (instant rotors) and with
``paper_motors`` (tau_up = tau_down = 0.05 s), run in turn A B A B ... so that drift of the machine's
speed falls on both alike; medians of ``--repeat`` pairs and the ratio lag / instant (min, median,
max over the pairs). docs/speed.md quotes it.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import statistics
import time

import numpy as np
import torch

from quadnn.config import build, compose_config
from quadnn.params import Vehicle
from quadnn.plant import BatchPlant
from quadnn.simulation import fly

LAG = Vehicle(tau_up=0.05, tau_down=0.05)  # conf/vehicle/paper_motors.yaml (tested equal below)


def one_vehicle(preset: str, duration: float) -> float:
    """us per control step of one compiled vehicle on the paper scenario (``vehicle=preset``), native
    loop, time series logged."""
    run = build(compose_config(["experiment=paper_scenario", f"vehicle={preset}", "sim.backend=compiled",
                                f"sim.duration={duration}", f"sim.transient={min(1.0, duration / 2)}"]))  # fmt: skip
    res = fly(run)
    assert res.summary["status"].iloc[0] == "ok"
    return 1e6 * res.timing.total / (duration * run.sim.rate)


def batch_step(vehicle: Vehicle, n: int, steps: int) -> float:
    """us per vehicle-step of ``BatchPlant.step`` for ``n`` vehicles from hover in a 5 m/s wind."""
    with BatchPlant(n, params=vehicle.fmu_params()) as bp:
        bp.reset()
        bp.diagnostics = False
        w = bp.plants[0].get(["omega_hover"])[0]
        rng = np.random.default_rng(0)
        omega = w * (1 + 0.05 * rng.standard_normal((n, 4)))  # commands away from the state: the lag works
        vw = np.tile([5.0, 1.0, 0.0], (n, 1))
        bp.step(omega, vw, 0.002)
        t0 = time.perf_counter()
        for k in range(steps):
            bp.step(omega if k % 2 else omega[:, ::-1].copy(), vw, 0.002)
        return 1e6 * (time.perf_counter() - t0) / (steps * n)


def paired(fa, fb, repeat: int) -> tuple[float, float, list[float]]:
    a, b = [], []
    for _ in range(repeat):
        a.append(fa())
        b.append(fb())
    return statistics.median(a), statistics.median(b), [y / x for x, y in zip(a, b, strict=True)]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--duration", type=float, default=5.0, help="s of flight of the one-vehicle case")
    ap.add_argument("--batches", default="1000,10000")
    args = ap.parse_args()
    torch.set_num_threads(1)
    one_vehicle("paper", 0.5)  # builds (or loads) the compiled artifact once
    rows = [
        (
            "one compiled vehicle, C loop, logged",
            *paired(
                lambda: one_vehicle("paper", args.duration),
                lambda: one_vehicle("paper_motors", args.duration),
                args.repeat,
            ),
        )
    ]
    for n in map(int, args.batches.split(",")):
        steps = max(20, 200_000 // n)
        rows.append(
            (
                f"BatchPlant.step, {n} vehicles",
                *paired(
                    lambda n=n, s=steps: batch_step(Vehicle(), n, s),
                    lambda n=n, s=steps: batch_step(LAG, n, s),
                    args.repeat,
                ),
            )
        )
    print(f"| case | instant us/veh-step | lag us/veh-step | lag / instant (min, median, max of {args.repeat} pairs) |")
    print("|---|---|---|---|")
    for name, a, b, r in rows:
        print(f"| {name} | {a:.3f} | {b:.3f} | {min(r):.3f}, {statistics.median(r):.3f}, {max(r):.3f} |")


if __name__ == "__main__":
    main()
