"""What a wind field over the airframe costs: uniform wind against shear + frozen turbulence, paired.

    python benchmarks/wind_field.py [--repeat 3] [--batches 1000,10000] [--duration 1]

Per vehicle-step time of the paper scenario on the compiled backend, without time series, for
``--batches`` vehicles: the paper's uniform wind in the C loop (today's fast path), the same in the
Python loop (``native=False``: what a field flies in), and the paper's mean wind plus a
boundary-layer shear and frozen von Karman turbulence (32 modes, the default) as fields, run in turn A B C A
B C ... so that drift falls on all alike; medians of ``--repeat`` rounds and the ratio to the
uniform C loop (min, median, max). docs/speed.md quotes it.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import statistics

import torch

from quadnn.config import build, compose_config
from quadnn.simulation import fly

FIELD = (
    "[{kind: shear, u_ref: 8.0, h_origin: 3.0},"
    " {kind: frozen_turbulence, sigma: 1.5, length: 10.0, advection: [8, 0, 0]}]"
)
CASES = {
    "uniform (C loop)": ([], True),
    "uniform (Python loop)": ([], False),
    "shear + frozen turbulence": ([f"wind.extra={FIELD}"], True),
}


def per_step(overrides: list[str], native: bool, batch: int, duration: float) -> float:
    """us per vehicle-step of ``batch`` compiled vehicles on the paper scenario."""
    run = build(compose_config(["experiment=paper_scenario", "sim.backend=compiled", f"sim.duration={duration}",
                                "sim.transient=0", "sim.log_every=0", *overrides]))  # fmt: skip
    res = fly(run, batch=batch, native=native)
    assert (res.summary["status"] == "ok").all(), res.summary["reason"].iloc[0]
    return 1e6 * res.timing.total / (duration * run.sim.rate * batch)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--duration", type=float, default=1.0)
    ap.add_argument("--batches", default="1000,10000")
    args = ap.parse_args()
    torch.set_num_threads(1)
    print("| case | vehicles | us per vehicle-step (median) | / uniform C loop (min, median, max) |")
    print("|---|---|---|---|")
    for batch in (int(n) for n in args.batches.split(",") if n):
        for ov, native in CASES.values():
            per_step(ov, native, min(batch, 10), 0.1)  # builds (or loads) the artifacts first
        times: dict[str, list[float]] = {n: [] for n in CASES}
        for _ in range(args.repeat):
            for name, (ov, native) in CASES.items():
                times[name].append(per_step(ov, native, batch, args.duration))
        base = times["uniform (C loop)"]
        for name in CASES:
            r = [t / b for t, b in zip(times[name], base, strict=True)]
            print(f"| {name} | {batch} | {statistics.median(times[name]):.2f} | "
                  f"{min(r):.2f}, {statistics.median(r):.2f}, {max(r):.2f} |", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
