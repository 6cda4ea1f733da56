"""Closed-loop speed on the paper scenario: per-step cost split, real-time factor, batch throughput.

    python benchmarks/closed_loop.py [--duration 20] [--batches 1,100,1000,10000] [--workers 2]

Prints two tables: (1) one vehicle at 500 Hz on one core, wall time per control step split into
controller + networks (+ allocation), plant (FMU step) and logging, and the real-time factor of
the whole run, for both backends, the compiled one with the Python loop and the C loop
(quadnn.compiled.native_loop; the compiled backend's default); (2) vehicle-steps per second and wall
time for batches flying the same scenario (no time series, online metrics only) on the compiled backend, the batch
split over ``--workers`` processes, with the controller / plant / loop split per step of one
process, and per vehicle in it (``us/veh``). The compiled artifacts are built first (once per machine,
cached in the user cache, quadnn.cache) and that one-off time is printed separately.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # idle BLAS threads spin and steal the core

import argparse
import resource
import time
from dataclasses import replace

import torch

from quadnn.config import Config, GustConf, TrajectoryConf, WindConf, build
from quadnn.params import ControllerParams, SimParams
from quadnn.period import BATCH_LAST_MIN
from quadnn.simulation import fly


def run_of(controller: str, sim: SimParams):
    """The paper scenario (conf/experiment/paper_scenario.yaml) as a validated run."""
    return build(
        Config(
            controller=ControllerParams(name=controller),
            wind=WindConf(speed=8.0, turbulence="light", gust=GustConf()),
            trajectory=TrajectoryConf("figure8", {"center": [0, 0, -2], "size": 2.0, "period": 10.0}),
            sim=sim,
        )
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=20.0, help="s of flight per run")
    ap.add_argument("--batches", default="1,100,1000,10000")
    ap.add_argument("--skip-single", action="store_true", help="only table (2)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="processes for the batches")
    ap.add_argument("--backends", default="eager,compiled", help="for table (1)")
    args = ap.parse_args()
    sim = SimParams(duration=args.duration, transient=min(5.0, args.duration / 2))
    torch.set_num_threads(1)
    print(f"torch {torch.__version__}, {os.cpu_count()} cores; paper scenario, {args.duration:g} s at 500 Hz")

    t0 = time.perf_counter()  # build or load the artifacts once, outside the timed runs
    short = SimParams(duration=0.01, transient=0.0, backend="compiled", log_every=0)
    for name in ("geometric", "adaptive"):
        fly(run_of(name, short))
    fly(run_of("adaptive", short), batch=BATCH_LAST_MIN)  # the batches' batch-last artifact
    print(f"compiled backend ready in {time.perf_counter() - t0:.1f} s (first build on a machine ~40 s per controller)")

    print("\n(1) one vehicle, one core, time series logged every step (loop: C = quadnn.compiled.native_loop)")
    print(
        f"{'controller':>10} {'backend':>9} {'loop':>6} {'ctrl+nets us':>13} {'plant us':>9} {'logging us':>11} "
        f"{'total us':>9} {'real-time factor':>17}"
    )
    for backend in [] if args.skip_single else args.backends.split(","):
        for native in (False, True) if backend == "compiled" else (False,):
            for name in ("geometric", "adaptive"):
                r = fly(run_of(name, replace(sim, backend=backend)), native=native)
                t = r.timing.per_step_us()
                loop = "C" if r.timing.native_steps else "Python"
                print(
                    f"{name:>10} {backend:>9} {loop:>6} {t['controller']:>13.1f} {t['plant']:>9.1f} "
                    f"{t['logging']:>11.1f} {t['total']:>9.1f} {args.duration / r.timing.total:>17.2f}"
                )
    print(f"\n(2) batches, adaptive controller, compiled, no time series, up to {args.workers} process(es)")
    print(
        f"{'vehicles':>8} {'workers':>7} {'wall s':>8} {'vehicle-steps/s':>16} {'us/vehicle-step':>16} "
        f"{'ctrl us/step':>13} {'plant us/step':>14} {'loop us/step':>13} "
        f"{'ctrl':>6} {'plant':>6} {'loop us/veh':>12} {'peak RSS MB':>12}"
    )
    for n in (int(b) for b in args.batches.split(",")):
        workers = 1 if n < 100 else args.workers  # process start-up (~3 s) only pays off for big batches
        t0 = time.perf_counter()
        r = fly(run_of("adaptive", replace(sim, log_every=0, backend="compiled")), batch=n, workers=workers)
        wall = time.perf_counter() - t0
        steps = r.timing.steps * n
        t = r.timing.per_step_us()
        loop = t["total"] - t["controller"] - t["plant"]
        per = -(-n // workers)  # vehicles in the (largest) process: the us/veh split is per process step
        rss = max(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
                  resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss) / 1024  # fmt: skip
        print(
            f"{n:>8d} {workers:>7d} {wall:>8.1f} {steps / wall:>16.0f} {wall / steps * 1e6:>16.2f} "
            f"{t['controller']:>13.0f} {t['plant']:>14.0f} {loop:>13.0f} "
            f"{t['controller'] / per:>6.2f} {t['plant'] / per:>6.2f} {loop / per:>12.2f} {rss:>12.0f}",
            flush=True,
        )


if __name__ == "__main__":
    main()
