"""The closed loop: controller and networks on torch, the FMU plant, wind fed to the plant each step.

The loop owns time: each control period ``dt = 1 / rate`` it reads the plant's outputs, evaluates
the controller (which computes its networks' weight rates), allocates rotor speeds, samples the
wind, advances the plant by ``dt`` with inputs held (zero-order hold), then integrates the
weights. Default rate 500 Hz: the fastest closed-loop attitude pole with the Lee 2010 gains is
about ``kOmega/J ~ 30 rad/s`` (5 Hz), so 500 Hz keeps the sample-and-hold delay two orders of
magnitude faster than the loop, as on the FDCL flight software, and fits the motor-update rates
of common ESCs.

Rows of the time series at time ``t_k`` hold the state at ``t_k``, the control computed from it,
and the plant's diagnostics (true ``Delta_1``, ``Delta_2``) evaluated at ``t_k`` with the rotor
speeds held over the previous period.
"""

from __future__ import annotations

import gc
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import torch

from quadnn.allocation import Allocator, rotor_positions
from quadnn.controllers import make_controller
from quadnn.params import ConfigError, ControllerParams, NetworksParams, Vehicle
from quadnn.period import BACKENDS, BLOCK_COLUMNS, N_LOGGED, ControlStep
from quadnn.plant import BatchPlant, PlantError
from quadnn.wind import WindModel


@dataclass(frozen=True)
class SimParams:
    """Time grid, seed and the divergence limits."""

    duration: float = 20.0  # s
    rate: float = 500.0  # Hz, control rate (see the module docstring)
    dt_internal: float = 0.002  # s, largest internal step of the FMU integrator
    seed: int = 0  # turbulence and initial weights
    transient: float = 5.0  # s, excluded from the "after transient" metrics
    max_position_error: float = 10.0  # m, beyond this a run is marked diverged
    log_every: int = 1  # keep every n-th step in the time series (0: no time series)
    backend: str = "eager"  # "eager" (reference) or "compiled" (AOTInductor, quadnn.aot)
    start_on_trajectory: bool = True  # v(0) = xd'(0); false: start at rest at xd(0)
    x0_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)  # m, initial position minus xd(0)

    def validate(self, prefix: str = "sim") -> None:
        for n in ("duration", "rate", "dt_internal", "max_position_error"):
            v = getattr(self, n)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ConfigError(f"{prefix}.{n} = {v!r}: must be a finite number > 0")
        if not (isinstance(self.log_every, int) and self.log_every >= 0):
            raise ConfigError(f"{prefix}.log_every = {self.log_every!r}: must be an integer >= 0")
        if len(self.x0_offset) != 3:
            raise ConfigError(f"{prefix}.x0_offset = {self.x0_offset!r}: must be three numbers (m)")
        if self.backend not in BACKENDS:
            raise ConfigError(f"{prefix}.backend = {self.backend!r}: allowed values are {list(BACKENDS)}")
        if not 0 <= self.transient < self.duration:
            raise ConfigError(f"{prefix}.transient = {self.transient!r}: must be in [0, duration)")


@dataclass
class Timing:
    controller: float = 0.0  # s, controller + networks + allocation
    plant: float = 0.0  # s, wind sampling + FMU step
    logging: float = 0.0  # s
    total: float = 0.0
    steps: int = 0

    def per_step_us(self) -> dict[str, float]:
        n = max(self.steps, 1)
        return {k: getattr(self, k) / n * 1e6 for k in ("controller", "plant", "logging", "total")}


@dataclass
class FlightResult:
    timeseries: pd.DataFrame | None  # long format: one row per (vehicle, time)
    summary: pd.DataFrame  # one row per vehicle
    timing: Timing = field(default_factory=Timing)


V3 = ("1", "2", "3")
LOG_COLUMNS = (
    ["t"] + [f"x_{i}" for i in V3] + [f"v_{i}" for i in V3] + [f"R_{i}{j}" for i in V3 for j in V3]
    + [f"Omega_{i}" for i in V3] + [f"xd_{i}" for i in V3] + [f"vd_{i}" for i in V3]
    + BLOCK_COLUMNS[:N_LOGGED]  # errors, f, M, rotor speeds, saturation, estimates, weight norms
    + [f"vw_{i}" for i in V3] + [f"Delta1_{i}" for i in V3] + [f"Delta2_{i}" for i in V3]
)  # fmt: skip
I_BLOCK = LOG_COLUMNS.index("ex_1")
I_VW = LOG_COLUMNS.index("vw_1")
I_DELTA = LOG_COLUMNS.index("Delta1_1")


def fly(
    vehicle: Vehicle,
    controller: ControllerParams,
    networks: NetworksParams,
    trajectory: Callable,
    wind: WindModel,
    sim: SimParams = SimParams(),
    batch: int = 1,
    threads: int = 1,
    progress: bool = False,
    plant: BatchPlant | None = None,
    plant_params: dict | None = None,
    fmu_path: str | None = None,
    on_progress: Callable[[float], None] | None = None,
    seeds: list[int] | None = None,
    x0_offset: np.ndarray | None = None,
    workers: int = 1,
) -> FlightResult:
    """Fly ``batch`` vehicles with the same configuration.

    Vehicle ``i`` draws its turbulence and initial weights from ``seeds[i]`` only (default
    ``sim.seed + i``), so a vehicle flies the same in a batch as alone; ``trajectory`` may carry a
    batch shape; ``x0_offset`` (``(3,)`` or ``(batch, 3)`` m) moves the start away from ``x_d(0)``.

    Returns the time series (if ``sim.log_every``), the per-vehicle summary and the timing.
    A vehicle whose state becomes non-finite, whose position error exceeds
    ``sim.max_position_error`` or which turns upside down stops, is marked ``diverged`` with the
    reason, and keeps what it logged.

    ``workers > 1`` splits the batch into that many contiguous groups, each flown in its own
    process (one core each: torch and the FMU single-threaded there); the results are the same
    as one process's, vehicle by vehicle, because each vehicle depends on its seed only.
    """
    vehicle.validate()
    controller.validate()
    networks.validate()
    sim.validate()
    seeds = [sim.seed + i for i in range(batch)] if seeds is None else [int(s) for s in seeds]
    if len(seeds) != batch:
        raise ValueError(f"{len(seeds)} seeds for a batch of {batch}")
    if workers > 1 and batch > 1:
        if plant is not None or trajectory(0.0)[0].dim() > 2:
            raise ValueError("workers > 1 needs an unbatched trajectory and no plant passed in")
        return _fly_in_processes(
            min(workers, batch), vehicle, controller, networks, trajectory, wind, sim,
            plant_params, fmu_path, seeds, x0_offset,
        )  # fmt: skip
    own_plant = plant is None
    if own_plant:
        params = {**vehicle.fmu_params(), "dt_internal": sim.dt_internal, **(plant_params or {})}
        plant = BatchPlant(batch, fmu_path=fmu_path, params=params, threads=threads)
    gc_was_on = gc.isenabled()
    gc.disable()  # the loop makes no reference cycles: collections would only cost time (~3 %)
    try:
        return _fly(
            plant, vehicle, controller, networks, trajectory, wind, sim, seeds, progress, on_progress, x0_offset
        )
    finally:
        if gc_was_on:
            gc.enable()
        if own_plant:
            plant.close()


_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def _fly_group(kwargs: dict) -> FlightResult:
    torch.set_num_threads(1)
    return fly(**kwargs, batch=len(kwargs["seeds"]))


def _fly_in_processes(
    workers, vehicle, controller, networks, trajectory, wind, sim, plant_params, fmu_path, seeds, x0_offset
) -> FlightResult:
    """:func:`fly` with the batch split over ``workers`` spawned processes; results merged in vehicle order."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    t0 = time.perf_counter()
    bounds = np.linspace(0, len(seeds), workers + 1).astype(int)
    offsets = None if x0_offset is None else np.broadcast_to(np.asarray(x0_offset, float), (len(seeds), 3))
    common = dict(vehicle=vehicle, controller=controller, networks=networks, trajectory=trajectory, wind=wind,
                  sim=sim, plant_params=plant_params, fmu_path=fmu_path)  # fmt: skip
    jobs = [
        {**common, "seeds": seeds[a:b], "x0_offset": None if offsets is None else offsets[a:b]}
        for a, b in zip(bounds[:-1], bounds[1:], strict=True)
    ]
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
    timing = Timing()
    for r in parts:  # per-step costs of one process (the mean over processes)
        for k in ("controller", "plant", "logging"):
            setattr(timing, k, getattr(timing, k) + getattr(r.timing, k) / workers)
    timing.steps = max(r.timing.steps for r in parts)
    timing.total = time.perf_counter() - t0
    summaries, series = [], []
    for (a, _), r in zip(zip(bounds[:-1], bounds[1:], strict=True), parts, strict=True):
        summaries.append(r.summary.assign(vehicle=r.summary["vehicle"] + a))
        if r.timeseries is not None:
            series.append(r.timeseries.assign(vehicle=r.timeseries["vehicle"] + a))
    summary = pd.concat(summaries, ignore_index=True)
    summary["wall_time"] = timing.total
    summary["real_time_factor"] = sim.duration / timing.total
    return FlightResult(pd.concat(series, ignore_index=True) if series else None, summary, timing)


def _fly(
    plant, vehicle, cparams, nparams, trajectory, wind, sim, seeds, progress, on_progress, x0_offset
) -> FlightResult:
    """The loop of :func:`fly` on an open plant."""
    wall0 = time.perf_counter()
    B = len(seeds)
    dt = 1.0 / sim.rate
    n_steps = int(round(sim.duration * sim.rate))
    C_T_prime, C_TQ = plant.plants[0].get(["C_T_prime", "C_TQ"])
    J = torch.tensor(vehicle.J, dtype=torch.float64)
    ctrl = make_controller(cparams, nparams, vehicle.m, J, vehicle.g)
    alloc = Allocator(rotor_positions(vehicle.d_h, vehicle.d_v), C_T_prime, C_TQ, vehicle.omega_min, vehicle.omega_max)
    control = ControlStep(ctrl, alloc, dt, seeds, sim.backend)
    xd0, _ = trajectory(0.0)
    x0 = np.broadcast_to(xd0[..., 0, :].numpy(), (B, 3)) + np.asarray(sim.x0_offset, float)
    if x0_offset is not None:
        x0 = x0 + np.broadcast_to(np.asarray(x0_offset, float), (B, 3))
    v0 = np.broadcast_to(xd0[..., 1, :].numpy(), (B, 3)) if sim.start_on_trajectory else None
    plant.reset(x0=x0, v0=v0)
    plant.diagnostics = bool(sim.log_every)  # true Delta_1, Delta_2 are only needed for the time series
    sampler = wind.sampler(dt, [np.random.default_rng(s) for s in seeds])

    y = torch.from_numpy(plant.out)[:, :18]  # shares memory with the plant's output buffer
    ix = plant.index
    d12 = slice(ix["Delta1_1"], ix["Delta1_1"] + 6)  # Delta1_1..3, Delta2_1..3 are adjacent
    assert ix["Delta2_1"] == ix["Delta1_1"] + 3
    i_sat, i_norms = BLOCK_COLUMNS.index("saturated"), BLOCK_COLUMNS.index("norm_W1")
    row = np.zeros((B, len(LOG_COLUMNS)))

    log_every = sim.log_every
    n_log = (n_steps + log_every - 1) // log_every + 1 if log_every else 0
    log = np.full((n_log, B, len(LOG_COLUMNS)), np.nan) if n_log else None
    status = np.array(["ok"] * B, dtype=object)
    reason = np.array([""] * B, dtype=object)
    t_end = np.full(B, sim.duration)
    alive = np.ones(B, dtype=bool)
    final_norms = np.zeros((B, 4))
    metrics = _Metrics(B, k_transient=int(round(sim.transient * sim.rate)))
    timing = Timing()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=n_steps, unit="step", mininterval=0.5, leave=False)
    tick = max(n_steps // 100, 1)
    all_alive = True
    with torch.inference_mode():
        for k in range(n_steps + 1):
            t = k * dt
            vw = sampler(t)  # (B, 3), also at the last row, so every logged row has its wind
            c0 = time.perf_counter()
            xd, b1d = trajectory(t)
            omega_t, block_t = control(y, xd, b1d)
            c1 = time.perf_counter()

            block = block_t.numpy()
            ex_n, eR_n = block[:, -2], block[:, -1]
            logged = alive.copy()  # the step that trips a limit is still logged
            # fast test first (a NaN fails every comparison), the per-vehicle masks only when it fails
            if not (
                ex_n.max() <= sim.max_position_error
                and plant.out[:, 14].min() >= 0
                and math.isfinite(plant.out[:, :18].sum())
            ):
                finite = np.isfinite(plant.out[:, :18]).all(-1) & np.isfinite(ex_n)
                limits = (
                    (~finite, "non-finite state"),
                    (ex_n > sim.max_position_error, f"position error > {sim.max_position_error} m"),
                    (plant.out[:, 14] < 0, "flipped over (R_33 < 0)"),  # b3 points up
                )
                for mask, why in limits:
                    for i in np.flatnonzero(alive & mask):
                        status[i], reason[i], t_end[i], alive[i] = "diverged", f"{why} at t={t:.3f} s", t, False
                        final_norms[i] = block[i, i_norms : i_norms + 4]
            if log is not None and k % log_every == 0:
                last = log[k // log_every]
                dst = last if logged.all() else row  # straight into the log unless some vehicles stopped
                dst[:, 0] = t
                dst[:, 1:19] = plant.out[:, :18]
                dst[:, 19:25] = xd.numpy()[..., :2, :].reshape(*xd.shape[:-2], 6)
                dst[:, I_BLOCK : I_BLOCK + N_LOGGED] = block[:, :N_LOGGED]
                dst[:, I_VW : I_VW + 3] = vw
                dst[:, I_DELTA : I_DELTA + 6] = plant.out[:, d12]
                if dst is row:
                    last[logged] = row[logged]
            c2 = time.perf_counter()
            if k == n_steps or not alive.any():
                final_norms[alive] = block[alive, i_norms : i_norms + 4]
                timing.controller += c1 - c0
                timing.logging += c2 - c1
                break
            metrics.add(ex_n, eR_n, block[:, i_sat], alive)

            c3 = time.perf_counter()
            if all_alive and not alive.all():
                all_alive = False
            if not all_alive and len(plant.active) != alive.sum():
                plant.set_active(alive)
            try:
                plant.step(omega_t.numpy(), vw, dt)
            except PlantError as exc:
                for i in exc.vehicles:
                    status[i], reason[i], t_end[i], alive[i] = (
                        "diverged",
                        f"plant: {exc}"[:300],
                        t + dt,
                        False,
                    )
                    final_norms[i] = block[i, i_norms : i_norms + 4]
            c4 = time.perf_counter()
            timing.controller += c1 - c0
            timing.logging += c2 - c1
            timing.plant += c4 - c3
            timing.steps += 1
            if bar is not None and k % tick == 0:
                bar.update(tick)
            if on_progress is not None and k % tick == 0:
                on_progress(k / n_steps)
    if bar is not None:
        bar.close()
    timing.total = time.perf_counter() - wall0

    acc = metrics.flush()
    n = np.maximum(acc["n"], 1)
    norms = dict(zip(("W1", "V1", "W2", "V2"), final_norms.T, strict=True))
    steps_flown = np.round(t_end * sim.rate)
    summary = pd.DataFrame({
        "vehicle": np.arange(B),
        "seed": seeds,
        "status": status.astype(str),
        "reason": reason.astype(str),
        "t_end": t_end,
        "rmse_ex": np.sqrt(acc["ex2"] / n),
        "max_ex": acc["exmax"],
        "rmse_eR": np.sqrt(acc["eR2"] / n),
        "max_eR": acc["eRmax"],
        "rmse_ex_all": np.sqrt(acc["ex2_all"] / np.maximum(steps_flown, 1)),
        "saturation_share": acc["sat"] / np.maximum(steps_flown, 1),
        **{f"final_norm_{k}": v for k, v in norms.items()},
        "wall_time": timing.total,
        "real_time_factor": sim.duration / timing.total if timing.total > 0 else np.inf,
    })  # fmt: skip
    mask = (~np.isfinite(summary["rmse_ex"])) | (summary["status"] != "ok")
    summary.loc[mask & (acc["n"] == 0), ["rmse_ex", "rmse_eR"]] = np.nan
    ts = None
    if log is not None:
        n_rows = min(n_log, k // log_every + 1)
        arr = log[:n_rows]
        ts = pd.DataFrame(arr.transpose(1, 0, 2).reshape(-1, len(LOG_COLUMNS)), columns=list(LOG_COLUMNS))
        ts.insert(0, "vehicle", np.repeat(np.arange(B), n_rows))
        ts = ts.dropna(subset=["t"]).reset_index(drop=True)
        ts["saturated"] = ts["saturated"].astype(bool)
    return FlightResult(ts, summary, timing)


class _Metrics:
    """Per-vehicle sums for the summary: ``|e_x|^2`` (all steps and after the transient), ``|e_R|^2``,
    maxima, saturated steps, counted while the vehicle is alive.

    Each period writes one row of a small history; every ``chunk`` periods the rows are reduced
    at once (three row writes per period instead of a dozen array operations).
    """

    def __init__(self, B: int, k_transient: int, chunk: int = 256) -> None:
        self.h = np.zeros((chunk, 4, B))  # |e_x|, |e_R|, saturated, alive
        self.j, self.k0, self.k_tr = 0, 0, k_transient
        self.acc = {k: np.zeros(B) for k in ("ex2", "ex2_all", "eR2", "exmax", "eRmax", "sat", "n")}

    def add(self, ex_n: np.ndarray, eR_n: np.ndarray, sat: np.ndarray, alive: np.ndarray) -> None:
        h = self.h[self.j]
        h[0], h[1], h[2], h[3] = ex_n, eR_n, sat, alive
        self.j += 1
        if self.j == len(self.h):
            self.flush()

    def flush(self) -> dict[str, np.ndarray]:
        h, acc = self.h[: self.j], self.acc
        alive = h[:, 3] > 0
        after = alive & (self.k0 + np.arange(self.j) >= self.k_tr)[:, None]
        ex, eR = h[:, 0], h[:, 1]
        acc["ex2_all"] += np.where(alive, ex * ex, 0.0).sum(0)
        acc["sat"] += np.where(alive, h[:, 2], 0.0).sum(0)
        acc["ex2"] += np.where(after, ex * ex, 0.0).sum(0)
        acc["eR2"] += np.where(after, eR * eR, 0.0).sum(0)
        if self.j:
            np.maximum(acc["exmax"], np.where(after, ex, 0.0).max(0), out=acc["exmax"])
            np.maximum(acc["eRmax"], np.where(after, eR, 0.0).max(0), out=acc["eRmax"])
        acc["n"] += after.sum(0)
        self.k0 += self.j
        self.j = 0
        return acc
