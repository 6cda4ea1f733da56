"""The closed loop: controller and approximators on torch, the FMU plant, wind fed to the plant each step.

The loop owns time. Each control period ``dt = 1 / rate``, at ``t_k = k dt``:

1. sample the wind at ``t_k`` (so every logged row carries the wind the plant is fed next);
2. evaluate the reference at ``t_k`` and the control period on the plant's outputs at ``t_k``: the
   law (which also advances its approximators' weights by one Euler step of their projected
   laws) and the allocation;
3. check for divergence, log the row, add the step to the online metrics;
4. advance the plant by ``dt`` with rotor speeds and wind held (zero-order hold).

The parts: :class:`Flight` (one run on an open plant: setup and :meth:`Flight.step`),
:class:`~quadnn.recorder.Recorder` (time series + online metrics),
:class:`~quadnn.monitor.DivergenceMonitor` and :class:`~quadnn.status.Status`.
"""

from __future__ import annotations

import gc
import multiprocessing as mp
import os
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import torch
from tqdm import tqdm

from quadnn import layout
from quadnn.allocation import Allocator, rotor_positions
from quadnn.compiled.native_loop import WINDOW, WindAhead, native_loop
from quadnn.config import Run
from quadnn.controllers import make_controller
from quadnn.controllers.model import believed
from quadnn.monitor import DivergenceMonitor
from quadnn.params import check_log_memory
from quadnn.period import ControlStep
from quadnn.plant import BatchPlant, PlantError
from quadnn.recorder import Recorder
from quadnn.wind.base import realise
from quadnn.wind.field import airframe_points, plant_wind


@dataclass
class Timing:
    """Wall time of the loop's parts (s) and the number of periods flown."""

    controller: float = 0.0  # controller + approximators + allocation
    plant: float = 0.0  # FMU step
    logging: float = 0.0  # divergence check, log row
    total: float = 0.0  # the whole flight, one-off builds excluded
    build: float = 0.0  # one-off builds (the compiled control period), not in ``total``
    steps: int = 0
    native_steps: int = 0  # of ``steps``, those flown by the native loop (quadnn.compiled.native_loop)

    def per_step_us(self) -> dict[str, float]:
        n = max(self.steps, 1)
        return {k: getattr(self, k) / n * 1e6 for k in ("controller", "plant", "logging", "total")}


@dataclass
class FlightResult:
    timeseries: pd.DataFrame | None  # long format: one row per (vehicle, time)
    summary: pd.DataFrame  # one row per vehicle
    timing: Timing = field(default_factory=Timing)


def fly(
    run: Run,
    batch: int = 1,
    seeds: Sequence[int] | None = None,
    x0_offsets: np.ndarray | None = None,
    progress: bool = False,
    on_progress: Callable[[float], None] | None = None,
    workers: int = 1,
    threads: int = 1,
    native: bool = True,
) -> FlightResult:
    """Fly ``batch`` vehicles of one validated run description (:func:`quadnn.config.build`).

    Vehicle ``i`` draws its turbulence and initial weights from ``seeds[i]`` only (default
    ``sim.seed + i``), so it flies the same in a batch as alone; ``run.trajectory`` may carry a
    batch shape. ``x0_offsets`` (``(3,)`` or ``(batch, 3)`` m) replaces ``sim.x0_offset``: the
    start minus ``x_d(0)``. A vehicle that leaves the envelope stops, is marked ``diverged`` with
    the reason, and keeps what it logged. ``workers > 1`` splits the batch over that many
    processes (one core each); results are the same, vehicle by vehicle. ``threads`` steps the
    plant instances on that many threads. ``native``: fly in C where that applies (the compiled
    backend, one plant thread, one reference for the batch: :mod:`quadnn.compiled.native_loop`, the same
    results to the bit); ``False`` keeps every period in Python.
    """
    seeds = [run.sim.seed + i for i in range(batch)] if seeds is None else [int(s) for s in seeds]
    if len(seeds) != batch:
        raise ValueError(f"{len(seeds)} seeds for a batch of {batch}")
    offsets = np.broadcast_to(np.asarray(run.sim.x0_offset if x0_offsets is None else x0_offsets, float), (batch, 3))
    need = check_log_memory(run.sim, batch)  # refused before anything is allocated
    if need > 0.5:
        print(f"quadnn: the time series will need {need:.2f} GB", file=sys.stderr)
    if workers > 1 and batch > 1:
        return _fly_in_processes(run, min(workers, batch), seeds, offsets, native)
    gc_was_on = gc.isenabled()
    gc.disable()  # the loop makes no reference cycles: collections would only cost time (~3 %)
    try:
        with BatchPlant(batch, fmu_path=run.plant.path(), params=run.plant.params, threads=threads) as plant:
            return Flight(run, plant, seeds, offsets, native).fly(progress, on_progress)
    finally:
        if gc_was_on:
            gc.enable()


class Flight:
    """One flight of ``len(seeds)`` vehicles on an open plant: set up in the constructor, then
    :meth:`step` per period or :meth:`fly` to the end."""

    def __init__(
        self, run: Run, plant: BatchPlant, seeds: Sequence[int], x0_offsets: np.ndarray, native: bool = True
    ) -> None:
        t0 = time.perf_counter()
        self.run, self.plant, self.seeds, sim = run, plant, list(seeds), run.sim
        self.B, self.dt = len(seeds), 1.0 / sim.rate
        self.n_steps = int(round(sim.duration * sim.rate))
        v, C_T_prime, C_TQ = believed(run.vehicle, run.controller.model)  # its own model, not the plant's
        alloc = Allocator(
            rotor_positions(v.d_h, v.d_v), C_T_prime, C_TQ, v.omega_min, v.omega_max, run.controller.allocation
        )
        xd0, _ = run.trajectory(0.0)
        x0 = np.broadcast_to(xd0[..., 0, :].numpy(), (self.B, 3)) + x0_offsets
        v0 = np.broadcast_to(xd0[..., 1, :].numpy(), (self.B, 3)) if sim.start_on_trajectory else None
        plant.reset(x0=x0, v0=v0)
        # the world's sensors and the flight computer's estimator and command queue (None: the ideal world);
        # the queue starts at the speeds the plant's rotors start at (their hover command, quadnn.plant)
        hover = torch.from_numpy(plant.out[:, layout.OUT["omega_r"]].copy())
        self.sensing = None if run.sensing.ideal else run.sensing.start(seeds, hover)
        self.control = ControlStep(
            make_controller(v, run.controller, run.networks), alloc, self.dt, seeds, sim.backend, self.sensing
        )
        # true Delta_1, Delta_2 are only needed for the time series; the sensors read der(v), der(Omega)
        plant.diagnostics = bool(sim.log_every) or self.sensing is not None
        # the uniform part of the wind, drawn ahead, and a field over space evaluated per period at the
        # centre and the true vehicle's rotor hubs (quadnn.wind.field; None: the wind is uniform)
        self.sampler, self.field = realise(run.wind, self.dt, [np.random.default_rng(s) for s in seeds])
        self.wind = WindAhead(self.sampler)  # (the native loop draws windows of it ahead)
        self.hubs = rotor_positions(run.vehicle.d_h, run.vehicle.d_v).numpy()
        self.native = native  # fly one vehicle's windows in C where that applies (quadnn.compiled.native_loop)
        self.y = torch.from_numpy(plant.out)  # shares memory with the plant's output buffer
        self.recorder = Recorder(
            self.B, self.n_steps, self.control.columns, sim.log_every, int(round(sim.transient * sim.rate))
        )
        self.monitor = DivergenceMonitor(self.B, sim.max_position_error, sim.duration, self.recorder.col["ex_norm"])
        self.col = self.recorder.col
        self.active_stale = False  # the plant steps exactly the vehicles still flying
        self.timing = Timing(build=self.control.build_seconds)
        self.events, self._events_done = run.events, -1  # the last period whose events were applied
        self.setup_seconds = time.perf_counter() - t0 - self.control.build_seconds

    def step(self, k: int) -> bool:
        """Period ``k``: control, check, log, and (unless it is the last row) advance the plant.
        Returns False when the flight is over (last row, or no vehicle left flying)."""
        t, plant, mon, rec, tm = k * self.dt, self.plant, self.monitor, self.recorder, self.timing
        self._apply_events(k)
        vw = self.wind(k, t)  # (B, 3), also at the last row, so every logged row has its wind
        dvw = None
        if self.field is not None:
            vw, dvw = self._field_wind(t, vw)
        c0 = time.perf_counter()
        xd, b1d = self.run.trajectory(t)
        if self.sensing is None:
            omega, block_t = self.control(self.y, xd, b1d)
        else:
            noise = torch.from_numpy(self.sensing.suite.window(k, 1)[0])
            self.sensing.suite.used(1)
            omega, block_t = self.control(self.control.inputs(self.y, noise), xd, b1d)
        c1 = time.perf_counter()
        block = block_t.numpy()
        logged = mon.alive.copy()  # the step that trips a limit is still logged
        xd_np = xd.numpy()
        if not mon.all_fine(plant.out, block, vw, xd_np):
            for idx in (mon.check(t, plant.out, block), mon.check_inputs(t, vw, xd_np, block)):
                if len(idx):
                    rec.freeze(idx, block)
                    self.active_stale = True
        rec.record(k, t, plant.out, xd_np, block, vw, logged)
        c2 = time.perf_counter()
        tm.controller += c1 - c0
        tm.logging += c2 - c1
        if k == self.n_steps or not mon.alive.any():
            rec.freeze(np.flatnonzero(mon.alive), block)
            return False
        rec.metrics.add(block, mon.alive)
        if self.active_stale:  # only after a vehicle stopped
            plant.set_active(mon.alive)
            self.active_stale = False
        c3 = time.perf_counter()
        try:
            if self.sensing is not None and self.sensing.split > 0:  # the delay ends inside the period
                r = self.sensing.split
                plant.step(omega[:, :4].numpy(), vw, r, dvw)
                plant.step(omega[:, 4:].numpy(), vw, self.dt - r, dvw)
            else:
                plant.step(omega.numpy(), vw, self.dt, dvw)
        except PlantError as exc:
            self._plant_failed(exc, t, block)
        tm.plant += time.perf_counter() - c3
        tm.steps += 1
        return True

    def _field_wind(self, t: float, vw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The plant's wind inputs in a field: the uniform part ``vw (B, 3)`` plus the field at each
        vehicle's centre, and the hubs' offsets ``(B, 12)``. A vehicle whose field is undefined or
        non-finite anywhere on its airframe gets a NaN wind: the monitor stops it (failed)."""
        assert self.field is not None
        w = np.asarray(self.field(t, airframe_points(self.plant.out, self.hubs)), dtype=float)
        centre, dvw = plant_wind(w)
        total = vw + centre
        bad = ~np.isfinite(dvw).all(-1)
        if bad.any():
            total[bad], dvw[bad] = np.nan, 0.0
        return total, dvw

    def _apply_events(self, k: int) -> None:
        """The events that act from period ``k`` (quadnn.events), once, on the vehicles still flying,
        before the period's control: its log row holds the state at ``t_k`` and the new parameters."""
        if not self.events or k <= self._events_done:
            return
        self._events_done = k
        values = self.events.at(k)
        if values:
            alive = np.flatnonzero(self.monitor.alive)
            try:
                self.plant.set(values, alive.tolist())
            except PlantError as exc:  # refused by the FMU (validated before flight: not expected)
                self.monitor.stop(alive, k * self.dt, f"plant: event at period {k}: {exc}"[:300])
                self.active_stale = True

    def _plant_failed(self, exc: PlantError, t: float, block: np.ndarray) -> None:
        """Stop the vehicles the plant failed on in the period from ``t``."""
        self.monitor.stop(exc.vehicles, t + self.dt, f"plant: {exc}"[:300])
        self.recorder.freeze(exc.vehicles, block)
        self.active_stale = True

    def _progress(
        self, k_from: int, k_to: int, tick: int, bar: tqdm | None, on_progress: Callable[[float], None] | None
    ) -> None:
        """Report the periods ``k_from .. k_to - 1`` flown: a bar tick and a callback at every
        multiple of ``tick`` among them (as the period-by-period loop did)."""
        for k in range(-(-k_from // tick) * tick, k_to, tick):
            if bar is not None:
                bar.update(tick)
            if on_progress is not None:
                on_progress(k / self.n_steps)

    def fly(self, progress: bool = False, on_progress: Callable[[float], None] | None = None) -> FlightResult:
        """Every period to the end; a progress bar (``progress``) or a callback with the fraction done."""
        wall0 = time.perf_counter()
        bar = None
        if progress:
            bar = tqdm(total=self.n_steps, unit="step", mininterval=0.5, leave=False)
        tick = max(self.n_steps // 100, 1)
        loop = native_loop(self) if self.native else None
        k = 0
        with torch.inference_mode():
            while k <= self.n_steps:
                k_from = k
                if loop is not None and k < self.n_steps and loop.applies():
                    self._apply_events(k)
                    nxt = self.events.next_from(k + 1)  # a window ends before the next event's period
                    done, why = loop.fly(k, min(WINDOW, self.n_steps - k, (nxt - k) if nxt is not None else WINDOW))
                    k += done
                    if why == 2:  # the plant failed in period k: as step() reports it
                        self._plant_failed(self.plant.failure(), k * self.dt, loop.block)
                        k += 1
                    elif why == 0:
                        self._progress(k_from, k, tick, bar, on_progress)
                        continue
                # period k in Python: the native loop left it (or does not apply)
                if not self.step(k):
                    break
                k += 1
                self._progress(k_from, k, tick, bar, on_progress)
        if loop is not None:
            loop.close()
        if bar is not None:
            bar.close()
        self.timing.total = time.perf_counter() - wall0 + self.setup_seconds
        series = self.recorder.timeseries(self.B)
        if series is not None and self.events:  # the parameters in force per row (one column per name set)
            series = series.assign(**self.events.columns(series["t"].to_numpy(), self.run.plant.params))
        return FlightResult(series, self.summary(series), self.timing)

    def summary(self, series: pd.DataFrame | None = None) -> pd.DataFrame:
        """One row per vehicle: status, reason, end time, metrics, timing; with sensing, the estimate's
        error after the transient from the time series ``series`` (NaN without one)."""
        mon, total = self.monitor, self.timing.total
        table = pd.DataFrame({
            "vehicle": np.arange(self.B),
            "seed": self.seeds,
            "status": mon.status.astype(str),
            "reason": mon.reason.astype(str),
            "t_end": mon.t_end,
            **self.recorder.summary_metrics(mon.t_end, self.run.sim.rate),
            "wall_time": total,
            "build_time": self.timing.build,
            "graph_sha256": self.control.graph_sha256,
            "real_time_factor": self.run.sim.duration / total if total > 0 else np.inf,
            "events_applied": self.events.describe(),  # "[]" without events
        })  # fmt: skip
        return table if self.sensing is None else table.assign(**self._estimate_metrics(series))

    def _estimate_metrics(self, series: pd.DataFrame | None) -> dict[str, np.ndarray]:
        """Per vehicle after the transient: RMS of the estimate's position (m) and attitude (rad) error,
        and the mean NEES (for an estimator with a covariance)."""
        cols = {k: np.full(self.B, np.nan) for k in ("est_rmse_x", "est_rmse_R", "est_nees_mean")}
        if series is None:
            return cols
        after = series[series["t"] >= self.run.sim.transient]
        groups = after.groupby("vehicle")
        ex = after[[f"est_ex_{i}" for i in "123"]].pow(2).sum(axis=1).groupby(after["vehicle"]).mean() ** 0.5
        eR = after[[f"est_eR_{i}" for i in "123"]].pow(2).sum(axis=1).groupby(after["vehicle"]).mean() ** 0.5
        cols["est_rmse_x"][ex.index.to_numpy()] = ex.to_numpy()
        cols["est_rmse_R"][eR.index.to_numpy()] = eR.to_numpy()
        if "nees" in after:
            nees = groups["nees"].mean()
            cols["est_nees_mean"][nees.index.to_numpy()] = nees.to_numpy()
        return cols


_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def _fly_group(job: tuple[Run, list[int], np.ndarray, bool]) -> FlightResult:
    run, seeds, offsets, native = job
    torch.set_num_threads(1)
    return fly(run, batch=len(seeds), seeds=seeds, x0_offsets=offsets, native=native)


def _fly_in_processes(
    run: Run, workers: int, seeds: list[int], offsets: np.ndarray, native: bool = True
) -> FlightResult:
    """:func:`fly` with the batch split over ``workers`` spawned processes; results merged in vehicle order."""

    if run.trajectory(0.0)[0].dim() > 2:
        raise ValueError("workers > 1 needs an unbatched trajectory")
    t0 = time.perf_counter()
    bounds = np.linspace(0, len(seeds), workers + 1).astype(int)
    jobs = [(run, seeds[a:b], offsets[a:b], native) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
    # one thread per process for every numerical library: idle BLAS threads spin and take the
    # cores the other workers need (the children read these when they start)
    saved = {k: os.environ.get(k) for k in _THREAD_VARS}
    os.environ.update(dict.fromkeys(_THREAD_VARS, "1"))
    try:
        with ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn")) as pool:
            parts = list(pool.map(_fly_group, jobs))
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    return _merge(parts, bounds, run.sim.duration, time.perf_counter() - t0)


def _merge(parts: list[FlightResult], bounds: np.ndarray, duration: float, wall: float) -> FlightResult:
    """One result from the groups' results, vehicles renumbered in batch order."""
    timing = Timing(build=max(r.timing.build for r in parts))
    for r in parts:  # per-step costs of one process (the mean over processes)
        for k in ("controller", "plant", "logging"):
            setattr(timing, k, getattr(timing, k) + getattr(r.timing, k) / len(parts))
    timing.steps = max(r.timing.steps for r in parts)
    timing.native_steps = max(r.timing.native_steps for r in parts)
    timing.total = wall - timing.build
    summaries, series = [], []
    for a, r in zip(bounds[:-1], parts, strict=True):
        summaries.append(r.summary.assign(vehicle=r.summary["vehicle"] + a))
        if r.timeseries is not None:
            series.append(r.timeseries.assign(vehicle=r.timeseries["vehicle"] + a))
    summary = pd.concat(summaries, ignore_index=True)
    summary["wall_time"] = timing.total
    summary["real_time_factor"] = duration / timing.total
    return FlightResult(pd.concat(series, ignore_index=True) if series else None, summary, timing)


__all__ = ["fly", "Flight", "FlightResult", "Timing"]
