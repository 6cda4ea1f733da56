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

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import torch

from quadnn.allocation import Allocator, rotor_positions
from quadnn.controllers import make_controller
from quadnn.params import ConfigError, ControllerParams, NetworksParams, Vehicle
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
    + [f"ex_{i}" for i in V3] + [f"ev_{i}" for i in V3] + [f"eR_{i}" for i in V3] + [f"eOmega_{i}" for i in V3]
    + ["Psi", "f"] + [f"M_{i}" for i in V3] + [f"omega_{j}" for j in ("1", "2", "3", "4")] + ["saturated"]
    + [f"vw_{i}" for i in V3] + [f"Delta1_{i}" for i in V3] + [f"Delta2_{i}" for i in V3]
    + [f"Delta1_bar_{i}" for i in V3] + [f"Delta2_bar_{i}" for i in V3] + ["norm_W1", "norm_V1", "norm_W2", "norm_V2"]
)  # fmt: skip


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
) -> FlightResult:
    """Fly ``batch`` vehicles with the same configuration.

    Vehicle ``i`` draws its turbulence and initial weights from ``seeds[i]`` only (default
    ``sim.seed + i``), so a vehicle flies the same in a batch as alone; ``trajectory`` may carry a
    batch shape; ``x0_offset`` (``(3,)`` or ``(batch, 3)`` m) moves the start away from ``x_d(0)``.

    Returns the time series (if ``sim.log_every``), the per-vehicle summary and the timing.
    A vehicle whose state becomes non-finite, whose position error exceeds
    ``sim.max_position_error`` or which turns upside down stops, is marked ``diverged`` with the
    reason, and keeps what it logged.
    """
    vehicle.validate()
    controller.validate()
    networks.validate()
    sim.validate()
    seeds = [sim.seed + i for i in range(batch)] if seeds is None else [int(s) for s in seeds]
    if len(seeds) != batch:
        raise ValueError(f"{len(seeds)} seeds for a batch of {batch}")
    own_plant = plant is None
    if own_plant:
        params = {**vehicle.fmu_params(), "dt_internal": sim.dt_internal, **(plant_params or {})}
        plant = BatchPlant(batch, fmu_path=fmu_path, params=params, threads=threads)
    try:
        return _fly(
            plant, vehicle, controller, networks, trajectory, wind, sim, seeds, progress, on_progress, x0_offset
        )
    finally:
        if own_plant:
            plant.close()


def _fly(
    plant, vehicle, cparams, nparams, trajectory, wind, sim, seeds, progress, on_progress, x0_offset
) -> FlightResult:
    """The loop of :func:`fly` on an open plant."""
    wall0 = time.perf_counter()
    B = len(seeds)
    dt = 1.0 / sim.rate
    n_steps = int(round(sim.duration * sim.rate))
    C_T_prime, C_TQ = plant.plants[0].get(["C_T_prime", "C_TQ"])
    J = torch.diag(torch.tensor(vehicle.J, dtype=torch.float64))
    ctrl = make_controller(cparams, nparams, vehicle.m, J, vehicle.g)
    ctrl.reset(seeds)
    alloc = Allocator(rotor_positions(vehicle.d_h, vehicle.d_v), C_T_prime, C_TQ, vehicle.omega_min, vehicle.omega_max)
    xd0, _ = trajectory(0.0)
    x0 = np.broadcast_to(xd0[..., 0, :].numpy(), (B, 3)) + np.asarray(sim.x0_offset, float)
    if x0_offset is not None:
        x0 = x0 + np.broadcast_to(np.asarray(x0_offset, float), (B, 3))
    v0 = np.broadcast_to(xd0[..., 1, :].numpy(), (B, 3)) if sim.start_on_trajectory else None
    plant.reset(x0=x0, v0=v0)
    sampler = wind.sampler(dt, [np.random.default_rng(s) for s in seeds])

    out = torch.from_numpy(plant.out)  # shares memory with the plant's output buffer
    x, v = out[:, 0:3], out[:, 3:6]
    R = out[:, 6:15].unflatten(-1, (3, 3))
    Omega = out[:, 15:18]
    ix = plant.index
    d12 = slice(ix["Delta1_1"], ix["Delta1_1"] + 6)  # Delta1_1..3, Delta2_1..3 are adjacent
    assert ix["Delta2_1"] == ix["Delta1_1"] + 3
    zeros3 = torch.zeros(B, 3, dtype=torch.float64)  # wind column, filled after sampling
    row = torch.empty(B, len(LOG_COLUMNS), dtype=torch.float64)
    row_np = row.numpy()
    i_vw = LOG_COLUMNS.index("vw_1")

    log_every = sim.log_every
    n_log = (n_steps + log_every - 1) // log_every + 1 if log_every else 0
    log = np.full((n_log, B, len(LOG_COLUMNS)), np.nan) if n_log else None
    status = np.array(["ok"] * B, dtype=object)
    reason = np.array([""] * B, dtype=object)
    t_end = np.full(B, sim.duration)
    alive = np.ones(B, dtype=bool)
    k_tr = int(round(sim.transient * sim.rate))
    acc = {k: np.zeros(B) for k in ("ex2", "ex2_all", "eR2", "exmax", "eRmax", "sat", "n")}
    timing = Timing()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=n_steps, unit="step", mininterval=0.5, leave=False)
    tick = max(n_steps // 100, 1)
    last = None
    all_alive = True
    with torch.inference_mode():
        for k in range(n_steps + 1):
            t = k * dt
            c0 = time.perf_counter()
            xd, b1d = trajectory(t)
            u = ctrl(x, v, R, Omega, xd, b1d)
            omega, sat = alloc(u.f, u.M)
            c1 = time.perf_counter()

            err_n = torch.linalg.vector_norm(torch.stack([u.ex, u.eR], dim=-2), dim=-1).numpy()
            ex_n, eR_n = err_n[:, 0], err_n[:, 1]
            finite = np.isfinite(plant.out[:, :18]).all(-1) & np.isfinite(ex_n)
            logged = alive.copy()  # the step that trips a limit is still logged
            if not (finite.all() and ex_n.max() <= sim.max_position_error and plant.out[:, 14].min() >= 0):
                limits = (
                    (~finite, "non-finite state"),
                    (ex_n > sim.max_position_error, f"position error > {sim.max_position_error} m"),
                    (plant.out[:, 14] < 0, "flipped over (R_33 < 0)"),  # b3 points up
                )
                for mask, why in limits:
                    for i in np.flatnonzero(alive & mask):
                        status[i], reason[i], t_end[i], alive[i] = "diverged", f"{why} at t={t:.3f} s", t, False
            if log is not None and k % log_every == 0:
                torch.cat(
                    [
                        torch.full((B, 1), t, dtype=torch.float64),
                        out[:, :18],
                        xd[..., :2, :].flatten(-2).expand(B, 6),
                        u.ex,
                        u.ev,
                        u.eR,
                        u.eOmega,
                        u.Psi.unsqueeze(-1),
                        u.f.unsqueeze(-1),
                        u.M,
                        omega,
                        sat.unsqueeze(-1),
                        zeros3,
                        out[:, d12],
                        u.Delta1_bar,
                        u.Delta2_bar,
                        _norms(ctrl, B),
                    ],
                    dim=-1,
                    out=row,
                )
                last = log[k // log_every]
                if logged.all():
                    last[:] = row_np
                else:
                    last[logged] = row_np[logged]
            c2 = time.perf_counter()
            if k == n_steps or not alive.any():
                timing.controller += c1 - c0
                timing.logging += c2 - c1
                break
            a = alive if all_alive else alive.astype(float)
            ex2 = ex_n * ex_n
            acc["ex2_all"] += a * ex2
            if k >= k_tr:
                acc["ex2"] += a * ex2
                acc["eR2"] += a * (eR_n * eR_n)
                np.maximum(acc["exmax"], a * ex_n, out=acc["exmax"])
                np.maximum(acc["eRmax"], a * eR_n, out=acc["eRmax"])
                acc["n"] += a
            acc["sat"] += a * sat.numpy()

            vw = sampler(t)
            if log is not None and k % log_every == 0:
                last[alive, i_vw : i_vw + 3] = vw[alive]
            c3 = time.perf_counter()
            if all_alive and not alive.all():
                all_alive = False
            if not all_alive and len(plant.active) != alive.sum():
                plant.set_active(alive)
            try:
                plant.step(omega.numpy(), vw, dt)
            except PlantError as exc:
                for i in exc.vehicles:
                    status[i], reason[i], t_end[i], alive[i] = (
                        "diverged",
                        f"plant: {exc}"[:300],
                        t + dt,
                        False,
                    )
            c4 = time.perf_counter()
            ctrl.advance(dt)
            c5 = time.perf_counter()
            timing.controller += (c1 - c0) + (c5 - c4)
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

    n = np.maximum(acc["n"], 1)
    norms = {k: v.numpy() for k, v in ctrl.weight_norms().items()}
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
        **{f"final_norm_{k}": norms.get(k, np.zeros(B)) for k in ("W1", "V1", "W2", "V2")},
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


def _norms(ctrl, B: int) -> torch.Tensor:
    """(B, 4) weight norms ||W1||, ||V1||, ||W2||, ||V2|| (zeros for controllers without networks)."""
    n = ctrl.weight_norms()
    if not n:
        return torch.zeros(B, 4, dtype=torch.float64)
    return torch.stack([n["W1"], n["V1"], n["W2"], n["V2"]], dim=-1)
