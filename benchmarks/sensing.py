"""What sensing costs: the ideal world against sensors, an estimator and a compute delay, paired in one sitting.

    python benchmarks/sensing.py [--repeat 3] [--duration 5] [--batches 1000]

Per vehicle-step time of the paper scenario on the compiled backend: one vehicle (time series
logged) and ``--batches`` vehicles (no time series), each under ``sensing=ideal``, under
``sensors=mocap estimator=complementary sim.compute_delay=0.002`` and under ``sensing=indoor``
(the EKF on motion capture, 2 ms of delay), all three on the C loop, run in turn A B C A B C ...
so that drift falls on all alike; medians of
``--repeat`` rounds and the ratio to ideal (min, median, max). docs/speed.md quotes it.

    python benchmarks/sensing.py --parts [--repeat 3] [--batches 1000] [--chunks 512,256]

Where a sensed period's time goes: ``--batches`` vehicles, 1 s of flight, the same cases and two
more (motion capture read by the truth estimator, with and without the delay), the flight's time
split as ``quadnn.simulation.Timing`` splits it (controller, plant, logging; the rest of the total
is the window's work outside the C loop: reference, wind, sensor noise, the flight's set-up).
``--chunks``: each case with each chunk size (``quadnn.period.CHUNK``, the vehicles per artifact
call), the sizes in turn within a round.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import statistics

import torch

from quadnn import period
from quadnn.config import build, compose_config
from quadnn.simulation import fly

CASES = {
    "ideal": ["sensing=ideal"],
    "complementary (C loop)": ["sensors=mocap", "estimator=complementary", "sim.compute_delay=0.002"],
    "indoor, EKF (C loop)": ["sensing=indoor"],
}
#: --parts: the sensors without a filter as well
PARTS_CASES = {
    "ideal": CASES["ideal"],
    "mocap, truth": ["sensors=mocap", "estimator=truth"],
    "mocap, truth, 2 ms delay": ["sensors=mocap", "estimator=truth", "sim.compute_delay=0.002"],
    **{k: v for k, v in CASES.items() if k != "ideal"},
}
PARTS = ("controller", "plant", "logging", "total")


def parts(overrides: list[str], batch: int, duration: float) -> dict[str, float]:
    """us per vehicle-step of ``batch`` compiled vehicles on the paper scenario, by :data:`PARTS`."""
    log = ["sim.log_every=1"] if batch == 1 else ["sim.log_every=0"]
    run = build(compose_config(["experiment=paper_scenario", "sim.backend=compiled", f"sim.duration={duration}",
                                f"sim.transient={min(1.0, duration / 2)}", *log, *overrides]))  # fmt: skip
    res = fly(run, batch=batch)
    assert (res.summary["status"] == "ok").all(), res.summary["reason"].iloc[0]
    assert res.timing.native_steps == res.timing.steps, "not flown on the C loop"
    return {k: 1e6 * getattr(res.timing, k) / (duration * run.sim.rate * batch) for k in PARTS}


def per_step(overrides: list[str], batch: int, duration: float) -> float:
    """us per vehicle-step of ``batch`` compiled vehicles on the paper scenario."""
    return parts(overrides, batch, duration)["total"]


def parts_table(batches: list[int], repeat: int, chunks: list[int]) -> None:
    """The ``--parts`` table: medians of ``repeat`` rounds, 1 s of flight, the ratio of the totals
    (to the ideal case of the same chunk size)."""
    print("| case | vehicles | chunk | controller | plant | logging | total | / ideal (median) |")
    print("|---|---|---|---|---|---|---|---|")
    for batch in batches:
        for over in PARTS_CASES.values():
            parts(over, batch, 0.2)  # builds (or loads) the artifacts first
        got: dict[tuple[str, int], list[dict[str, float]]] = {(n, c): [] for n in PARTS_CASES for c in chunks}
        for _ in range(repeat):
            for c in chunks:
                period.CHUNK = c
                for name, over in PARTS_CASES.items():
                    got[name, c].append(parts(over, batch, 1.0))
        for (name, c), rounds in got.items():
            med = {k: statistics.median(r[k] for r in rounds) for k in PARTS}
            ideal = got["ideal", c]
            ratio = statistics.median(r["total"] / i["total"] for r, i in zip(rounds, ideal, strict=True))
            cells = " | ".join(f"{med[k]:.2f}" for k in PARTS)
            print(f"| {name} | {batch} | {c} | {cells} | {ratio:.2f} |", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--duration", type=float, default=5.0, help="s of flight of the one-vehicle case")
    ap.add_argument("--batches", default="1000")
    ap.add_argument("--parts", action="store_true", help="the time split by part, and the sensors without a filter")
    ap.add_argument("--chunks", default=str(period.CHUNK), help="--parts: vehicles per artifact call, each in turn")
    args = ap.parse_args()
    torch.set_num_threads(1)
    if args.parts:
        chunks = [int(c) for c in args.chunks.split(",")]
        parts_table([int(n) for n in args.batches.split(",") if n], args.repeat, chunks)
        return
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
