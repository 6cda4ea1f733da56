"""Hydra configuration: the structured schema of ``conf/``, validation and the objects a run needs.

The schema is the frozen parameter dataclasses of :mod:`quadnn.params` and the few below,
registered in Hydra's ``ConfigStore`` as ``config_schema``; ``conf/config.yaml`` lists it first in
its defaults, so a misspelt key or a wrong type fails at composition. :func:`build` then checks
what Hydra cannot (physical ranges, registry names, trajectory and wind arguments) and raises
:class:`~quadnn.params.ConfigError` naming the key, before any simulation starts.
"""

from __future__ import annotations

import dataclasses
import inspect
import json
import math
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from fmpy import read_model_description
from hydra import compose, initialize_config_dir
from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig, OmegaConf

from quadnn import bisect, layout, stability
from quadnn._layout_names import ARRAYS_3
from quadnn.allocation import rotor_positions
from quadnn.conf import CONF_DIR
from quadnn.estimators import EstimatorConf
from quadnn.events import Event, EventSchedule, schedule
from quadnn.flapping import check_flyable
from quadnn.fmu.variables import VW_MAX
from quadnn.params import ConfigError, ControllerParams, NetworksParams, SimParams, Vehicle
from quadnn.plant import default_fmu_path
from quadnn.plugins import import_plugins
from quadnn.ranges import check_fields, check_finite_tree, num
from quadnn.sensing import IDEAL, SensingSpec
from quadnn.sensors.suite import SensorsConf
from quadnn.stability import Assumptions
from quadnn.trajectory import TRAJECTORIES, Trajectory, make_trajectory
from quadnn.wind import Constant, Dryden, Gust, Sum, WindModel, make_wind, wind_window
from quadnn.wind.base import realise
from quadnn.wind.dryden import SEVERITY_W20_KT
from quadnn.wind.field import check_field

TURBULENCE = ["none", *SEVERITY_W20_KT]


@dataclass(frozen=True)
class PlantConf:
    """The FMU: its path (default: built from ``fmu/``) and model switches."""

    fmu: str | None = None  # path to a QuadrotorWind FMU (FMI 2.0 or 3.0); null: the package's, built into the cache
    aero: bool = True  # blade-element wind model; false: the plant equals the controller model
    fmi: int = 2  # the package's FMU to fly when fmu is null: 2 (QuadrotorWind.fmu) or 3 (QuadrotorWind3.fmu)

    def validate(self, prefix: str = "plant") -> None:
        """A given FMU must open as a Co-Simulation FMU with every variable quadnn reads and sets."""
        if self.fmi not in (2, 3):
            raise ConfigError(f"{prefix}.fmi = {self.fmi!r}: allowed [2, 3]")
        if self.fmu is not None:
            check_fmu(self.fmu, f"{prefix}.fmu")


def check_fmu(path: str, key: str) -> None:
    """Open ``path`` and check its model description against :mod:`quadnn.layout`; ConfigError naming ``key``."""

    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"{key} = {path!r}: no such file" if not p.exists() else f"{key} = {path!r}: not a file")
    if not zipfile.is_zipfile(p):
        raise ConfigError(f"{key} = {path!r}: not an FMU (not a zip archive)")
    try:
        md = read_model_description(str(p))
    except Exception as exc:  # fmpy raises many kinds for a broken archive or XML
        raise ConfigError(f"{key} = {path!r}: unreadable FMU ({type(exc).__name__}: {exc})") from None
    if md.coSimulation is None:
        raise ConfigError(f"{key} = {path!r}: the FMU has no Co-Simulation interface")
    names = {v.name for v in md.modelVariables}
    needed = [*layout.READ, *layout.INPUTS, *Vehicle().fmu_params(), "dt_internal", "aero", "C_T_prime", "C_TQ"]
    if str(md.fmiVersion).startswith("3"):  # arrays: x, v, R, omega, ... hold the scalars quadnn names
        names |= {m for n in list(names) for m in ARRAYS_3.get(n, ())}
    missing = [n for n in needed if n not in names]
    if missing:
        raise ConfigError(f"{key} = {path!r}: the FMU lacks the variables {missing[:8]} (see quadnn.layout)")


@dataclass(frozen=True)
class GustConf:
    amplitude: list[float] = num(factory=lambda: [0.0, 3.0, 0.0], gt=-100, lt=100, length=3)  # m/s, peak
    start: float = num(12.0, ge=0)  # s
    duration: float = num(2.0, gt=0)  # s


@dataclass(frozen=True)
class WindConf:
    """Mean wind + Dryden turbulence + optional 1-cos gust, sinusoid and recorded profile (summed)."""

    speed: float = num(0.0, ge=0, le=100)  # m/s, mean wind speed
    direction: float = num(0.0, ge=-360, le=360)  # deg, from e1 toward e2 (the wind blows toward this heading)
    turbulence: str = "none"  # none | light | moderate | severe (MIL-F-8785C W20 = 15/30/45 kt)
    turbulence_spec: str = "mil-f-8785c"  # or mil-hdbk-1797
    altitude: float = num(
        10.0, ge=3.048, lt=304.8, why="m; the low-altitude Dryden forms hold for 10 ft <= h < 1000 ft"
    )
    gust: GustConf | None = None
    extra: list[Any] = field(default_factory=list)  # more models as {kind: ..., ...}, e.g. csv, sinusoid

    def model(self, dt: float = 0.002, duration: float = 1.0) -> WindModel:
        """The summed wind model, validated and probed on the run's grid (finite, ``(1, 3)``)."""
        check_fields(self, "wind")
        if self.gust is not None:
            check_fields(self.gust, "wind.gust")
        check_finite_tree(list(self.extra), "wind.extra")
        if self.turbulence not in TURBULENCE:
            raise ConfigError(f"wind.turbulence = {self.turbulence!r}: allowed {TURBULENCE}")
        d = math.radians(self.direction)
        u = (math.cos(d), math.sin(d), 0.0)
        parts: list[WindModel] = [Constant([self.speed * c for c in u])]
        if self.turbulence != "none":
            try:
                parts.append(
                    Dryden(
                        severity=self.turbulence,
                        altitude=self.altitude,
                        airspeed=self.speed,
                        spec=self.turbulence_spec,
                        direction=u,
                    )
                )
            except ValueError as exc:
                raise ConfigError(f"wind: {exc}") from None
        if self.gust is not None:
            try:
                parts.append(Gust(list(self.gust.amplitude), self.gust.start, self.gust.duration))
            except ValueError as exc:
                raise ConfigError(f"wind.gust: {exc}") from None
        for i, spec in enumerate(self.extra):
            try:
                parts.append(make_wind(dict(spec)))
            except Exception as exc:  # a user's model may raise anything: it is this key's error
                raise ConfigError(f"wind.extra[{i}]: {exc}") from None
        model = parts[0] if len(parts) == 1 else Sum(parts)
        _probe_wind(model, dt, duration)
        return model


#: the most periods of a flight the wind probe samples (~67 min at 500 Hz); past them the FMU's own
#: input check stops a vehicle whose wind leaves its bounds
PROBE_PERIODS = 2_000_000


def _probe_wind(model: WindModel, dt: float, duration: float) -> None:
    """Sample the wind of one vehicle (seed 0) at every period of the flight (at most
    :data:`PROBE_PERIODS`), in windows of 4096: a value that is non-finite, misshapen, or outside
    the FMU's wind input bounds (``vw_i`` in [-VW_MAX, VW_MAX] m/s) is a ConfigError naming the
    time and the value, before anything flies. Recorded profiles are also checked whole when
    they are read (:class:`quadnn.wind.CSVProfile`)."""

    try:
        sample, _ = realise(model, dt, [np.random.default_rng(0)])  # the uniform part (fields: _probe_field)
        k_max = min(max(int(round(duration / dt)), 1), PROBE_PERIODS)
        for k0 in range(0, k_max + 1, 4096):
            ts = np.arange(k0, min(k0 + 4096, k_max + 1)) * dt
            w = np.asarray(wind_window(sample, ts))
            if w.shape != (len(ts), 1, 3):
                raise ValueError(f"the wind sampler gives shape {w.shape[1:]} (need (1, 3) for one vehicle)")
            bad = ~(np.abs(w) <= VW_MAX).all(axis=(1, 2))  # NaN fails the comparison too
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                what = "need finite" if not np.isfinite(w[i]).all() else f"outside the FMU's bound of +-{VW_MAX:g} m/s"
                raise ValueError(f"wind at t = {ts[i]:g} s is {w[i, 0].tolist()} m/s ({what})")
    except ConfigError:
        raise
    except Exception as exc:
        raise ConfigError(f"wind: {exc}") from None


#: reference times a wind field is probed at, over the flight
FIELD_PROBES = 201


def _probe_field(model: WindModel, dt: float, duration: float, trajectory: Trajectory, vehicle: Vehicle) -> None:
    """A wind field (``uniform = False`` parts, :mod:`quadnn.wind.field`) evaluated for one vehicle
    (seed 0) on the reference's airframe points (level attitude) at :data:`FIELD_PROBES` times: a
    value that is misshapen, non-finite (a tabulated field's grid the reference leaves) or outside
    the FMU's wind bound is a ConfigError naming the time, the point and the value, before anything
    flies."""
    if getattr(model, "uniform", True):
        return
    try:
        _, field = realise(model, dt, [np.random.default_rng(0)])
        assert field is not None
        hubs = rotor_positions(vehicle.d_h, vehicle.d_v).numpy()
        for t in np.unique(np.round(np.linspace(0.0, duration, FIELD_PROBES) / dt)) * dt:
            x = np.asarray(trajectory(float(t))[0][..., 0, :], dtype=float).reshape(-1, 3)[:1]  # (1, 3)
            points = np.concatenate([x[:, None], x[:, None] + hubs[None]], axis=1)  # (1, 5, 3), R = I
            w = check_field(field, float(t), points)
            if not (np.abs(w) <= VW_MAX).all():
                raise ValueError(f"wind field at t = {t:g} s is {w[0].tolist()} m/s (outside +-{VW_MAX:g} m/s)")
    except Exception as exc:
        raise ConfigError(f"wind: {type(exc).__name__}: {exc}") from None


@dataclass(frozen=True)
class TrajectoryConf:
    """A registry name from :mod:`quadnn.trajectory` and the builder's keyword arguments."""

    name: str = "figure8"
    params: dict[str, Any] = field(default_factory=dict)

    def build(self, duration: float = 1.0) -> Trajectory:
        """The trajectory, its reference checked finite at 11 times over ``duration`` s."""
        if self.name not in TRAJECTORIES:
            raise ConfigError(f"trajectory.name = {self.name!r}: allowed {sorted(TRAJECTORIES)}")
        check_finite_tree(dict(self.params), "trajectory.params")
        try:
            traj = make_trajectory(self.name, **dict(self.params))
        except TypeError as exc:
            allowed = list(inspect.signature(TRAJECTORIES[self.name]).parameters)
            raise ConfigError(f"trajectory.params for {self.name!r}: {exc}; allowed {allowed}") from None
        except Exception as exc:  # e.g. period = 0
            raise ConfigError(f"trajectory.params for {self.name!r}: {type(exc).__name__}: {exc}") from None
        for k in range(11):
            t = duration * k / 10
            try:
                xd, b1d = traj(t)
                finite = bool(xd.isfinite().all() and b1d.isfinite().all())
            except Exception as exc:
                raise ConfigError(f"trajectory.params for {self.name!r}: at t = {t:g} s: {exc}") from None
            if not finite:
                raise ConfigError(f"trajectory.params for {self.name!r}: non-finite reference at t = {t:g} s")
        return traj


@dataclass(frozen=True)
class Config:
    """The whole run: one field per config group of ``conf/``."""

    vehicle: Vehicle = field(default_factory=Vehicle)
    plant: PlantConf = field(default_factory=PlantConf)
    controller: ControllerParams = field(default_factory=ControllerParams)
    network: NetworksParams = field(default_factory=NetworksParams)
    wind: WindConf = field(default_factory=WindConf)
    trajectory: TrajectoryConf = field(default_factory=TrajectoryConf)
    sim: SimParams = field(default_factory=SimParams)
    name: str = "flight"  # label of the run in tables and figures
    figures: bool = True  # write the per-run figures
    plugins: list[str] = field(default_factory=list)  # modules (or .py files) imported first: user registrations
    stability: Assumptions = field(default_factory=Assumptions)  # Prop. 2's given constants (quadnn.stability)
    events: list[Event] = field(default_factory=list)  # timed plant changes (quadnn.events): faults, payloads
    sensors: SensorsConf = field(default_factory=SensorsConf)  # what the vehicle measures with (quadnn.sensors)
    estimator: EstimatorConf = field(default_factory=EstimatorConf)  # the flight computer's (quadnn.estimators)


def schema() -> DictConfig:
    """The structured schema as a writable DictConfig (frozen dataclasses would be read-only)."""
    node = OmegaConf.structured(Config)

    def unfreeze(n: Any) -> None:
        OmegaConf.set_readonly(n, False)
        if isinstance(n, DictConfig):
            for k in n.keys():
                child = n._get_node(k)
                if isinstance(child, DictConfig):
                    unfreeze(child)

    unfreeze(node)
    return node


def scale(value: Any, factor: float) -> Any:
    """The ``${scale:x,f}`` resolver of ``conf/``: ``x * f`` for a number, element-wise for a list
    (``controller.model.m: ${scale:${vehicle.m},1.3}``: a model error relative to the vehicle,
    whichever vehicle preset is chosen; conf/model_error/)."""
    if isinstance(value, bool) or not isinstance(factor, int | float) or isinstance(factor, bool):
        raise ConfigError(f"${{scale:{value},{factor}}}: scale takes a number or a list of numbers, and a number")
    if isinstance(value, int | float):
        return float(value) * float(factor)
    try:
        return [float(v) * float(factor) for v in value]
    except (TypeError, ValueError):
        raise ConfigError(f"${{scale:{value},{factor}}}: scale takes a number or a list of numbers") from None


if not OmegaConf.has_resolver("scale"):  # at import: a launcher's worker resolves the configs it is sent
    OmegaConf.register_new_resolver("scale", scale)


def register() -> None:
    """Register ``config_schema`` and ``hydra/sweeper=bisect`` with Hydra's ConfigStore (idempotent)."""
    ConfigStore.instance().store(name="config_schema", node=schema())
    bisect.register()


def compose_config(overrides: list[str] | tuple[str, ...] = ()) -> DictConfig:
    """``conf/config.yaml`` with Hydra overrides, as the command line composes it (``experiment=...``,
    ``vehicle=paper_motors``, ``sim.duration=5``), outside a Hydra app; :func:`build` validates it."""
    register()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        return compose("config", overrides=list(overrides))


@dataclass(frozen=True)
class PlantSpec:
    """The one way to name the plant: an FMU file (None: the package's, built on demand) and its parameters."""

    fmu: str | None
    params: dict[str, Any]  # FMU parameter values by name (the vehicle's, dt_internal, aero)
    fmi: int = 2  # which of the package's FMUs ``fmu=None`` means (2.0 or 3.0)

    def path(self) -> Any:
        """The FMU file to fly: the given one, or the package's (built on demand)."""

        return self.fmu or default_fmu_path(self.fmi)


@dataclass(frozen=True)
class Run:
    """A validated run description: what :func:`quadnn.simulation.fly` flies.

    Built once by :func:`build`; ``dataclasses.replace(run, trajectory=...)`` swaps a part (e.g.
    a trajectory with a batch shape, which no config file can express).
    """

    cfg: Config
    vehicle: Vehicle
    controller: ControllerParams  # resolved: options as the controller's Options dataclass
    networks: NetworksParams  # resolved: each network its architecture's parameter dataclass
    sim: SimParams
    trajectory: Trajectory
    wind: WindModel
    plant: PlantSpec
    stability: tuple = ()  # quadnn.stability rows for the built parts, computed once by build() (empty: not covered)
    events: EventSchedule = field(default_factory=EventSchedule)  # cfg.events on the period grid, validated
    sensing: SensingSpec = IDEAL  # sensors, estimator and compute delay (quadnn.sensing), validated

    @property
    def name(self) -> str:
        return self.cfg.name


def build(cfg: DictConfig | Config) -> Run:
    """Turn a config into a validated :class:`Run`; raises ConfigError naming the key.

    The only place configs are validated. ``cfg.plugins`` are imported first, so that names
    registered there (controllers, architectures, activations, winds, trajectories) resolve.
    """
    import_plugins(list((cfg.get("plugins") if isinstance(cfg, DictConfig) else cfg.plugins) or []))
    if isinstance(cfg, DictConfig):
        check_keys(cfg)
    c: Config = OmegaConf.to_object(cfg) if isinstance(cfg, DictConfig) else cfg  # type: ignore[assignment]
    c.vehicle.validate()
    check_flyable(c.vehicle)
    c.sim.validate()
    controller = c.controller.resolve(c.sim)
    networks = c.network.resolve()
    c.plant.validate()
    trajectory = c.trajectory.build(c.sim.duration)
    wind = c.wind.model(1.0 / c.sim.rate, c.sim.duration)
    _probe_field(wind, 1.0 / c.sim.rate, c.sim.duration, trajectory, c.vehicle)
    params = {**c.vehicle.fmu_params(), "dt_internal": c.sim.dt_internal, "aero": c.plant.aero}
    events = schedule(c.events, c.sim.duration, c.sim.rate, params)
    sensing = SensingSpec(c.sensors, c.estimator, c.sim.compute_delay, c.sim.rate, c.sim.dt_internal, c.vehicle.g,
                          c.controller.acceleration == "accelerometer")  # fmt: skip
    sensing.check()
    run = Run(c, c.vehicle, controller, networks, c.sim, trajectory, wind, PlantSpec(c.plant.fmu, params, c.plant.fmi),
              events=events, sensing=sensing)  # fmt: skip
    c.stability.validate()
    if stability.applies(run) is None:  # the paper's conditions on c1, c2 (eqs. c10, c20), before anything flies
        run = dataclasses.replace(run, stability=tuple(stability.check(run, c.stability)))
    return run


def check_keys(node: DictConfig, prefix: str = "") -> None:
    """Every key of a node typed by a dataclass is one of its fields (``+unknown.key=1`` adds one that
    the schema's struct mode let through); else a ConfigError naming the key's path and the allowed
    keys. Nodes typed ``dict`` or ``Any`` (``trajectory.params``, a network's architecture keys)
    are checked by their owners."""
    typ = OmegaConf.get_type(node)
    if typ is not None and dataclasses.is_dataclass(typ):
        allowed = [f.name for f in dataclasses.fields(typ)]
        for key in map(str, node.keys()):
            if key not in allowed:
                raise ConfigError(f"{prefix}{key}: no such key; allowed under {prefix.rstrip('.') or 'the top level'}: "
                                  f"{allowed}")  # fmt: skip
    for key in map(str, node.keys()):
        child = node._get_node(key)
        if isinstance(child, DictConfig) and not child._is_none() and not child._is_missing():
            check_keys(child, f"{prefix}{key}.")


def flatten(cfg: DictConfig | Config, prefix: str = "") -> dict[str, Any]:
    """The resolved config as flat ``a.b.c`` columns for the summary row; a list stays a list
    (a Parquet list column), its mappings as JSON text (e.g. ``wind.extra``)."""

    node = OmegaConf.structured(cfg) if not isinstance(cfg, DictConfig) else cfg
    data = OmegaConf.to_container(node, resolve=True)
    columns: dict[str, Any] = {}

    def walk(d: Any, p: str) -> None:
        if isinstance(d, dict):
            for k, v in d.items():
                walk(v, f"{p}{k}.")
        elif isinstance(d, list):
            columns[p[:-1]] = [json.dumps(x, sort_keys=True) if isinstance(x, dict | list) else x for x in d]
        else:
            columns[p[:-1]] = d

    walk(data, prefix)
    return columns
