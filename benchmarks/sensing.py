"""What sensing costs: the ideal world against sensors, an estimator and a compute delay, paired in one sitting.

    python benchmarks/sensing.py [--repeat 3] [--duration 5] [--batches 1000]

Per vehicle-step time of the paper scenario on the compiled backend: one vehicle (time series
logged) and ``--batches`` vehicles (no time series), each under ``sensing=ideal``, under
``sensors=mocap estimator=complementary sim.compute_delay=0.002`` and under ``sensing=indoor``
(the EKF on motion capture, 2 ms of delay), all three on the C loop, run in turn A B C A B C ...
so that drift falls on all alike; medians of
``--repeat`` rounds and the ratio to ideal (min, median, max). docs/speed.md quotes it.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import statistics

import torch

from quadnn.config import build, compose_config
from quadnn.simulation import fly

CASES = {
    "ideal": ["sensing=ideal"],
    "complementary (C loop)": ["sensors=mocap", "estimator=complementary", "sim.compute_delay=0.002"],
    "indoor, EKF (C loop)": ["sensing=indoor"],
}


def per_step(overrides: list[str], batch: int, duration: float) -> float:
    """us per vehicle-step of ``batch`` compiled vehicles on the paper scenario."""
    log = ["sim.log_every=1"] if batch == 1 else ["sim.log_every=0"]
    run = build(compose_config(["experiment=paper_scenario", "sim.backend=compiled", f"sim.duration={duration}",
                                f"sim.transient={min(1.0, duration / 2)}", *log, *overrides]))  # fmt: skip
    res = fly(run, batch=batch)
    assert (res.summary["status"] == "ok").all(), res.summary["reason"].iloc[0]
    assert res.timing.native_steps == res.timing.steps, "not flown on the C loop"
    return 1e6 * res.timing.total / (duration * run.sim.rate * batch)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--duration", type=float, default=5.0, help="s of flight of the one-vehicle case")
    ap.add_argument("--batches", default="1000")
    args = ap.parse_args()
    torch.set_num_threads(1)
    plans = [(1, args.duration, list(CASES))]
    plans += [(int(n), 1.0, list(CASES)) for n in args.batches.split(",") if n]
    print("| case | vehicles | us per vehicle-step (median) | / ideal (min, median, max) |")
    print("|---|---|---|---|")
    for batch, duration, names in plans:
        for name in names:
            per_step(CASES[name], batch, min(duration, 0.5))  # builds (or loads) the artifacts first
        times: dict[str, list[float]] = {n: [] for n in names}
        for _ in range(args.repeat):
            for name in names:
                times[name].append(per_step(CASES[name], batch, duration))
        for name in names:
            r = [t / i for t, i in zip(times[name], times["ideal"], strict=True)]
            print(f"| {name} | {batch} | {statistics.median(times[name]):.2f} | "
                  f"{min(r):.2f}, {statistics.median(r):.2f}, {max(r):.2f} |", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
