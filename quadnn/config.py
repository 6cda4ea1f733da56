"""Hydra configuration: the structured schema of ``conf/``, validation and the objects a run needs.

The schema is the frozen parameter dataclasses of :mod:`quadnn.params` and the few below,
registered in Hydra's ``ConfigStore`` as ``config_schema``; ``conf/config.yaml`` lists it first in
its defaults, so a misspelt key or a wrong type fails at composition. :func:`build` then checks
what Hydra cannot (physical ranges, registry names, trajectory and wind arguments) and raises
:class:`~quadnn.params.ConfigError` naming the key, before any simulation starts.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from quadnn.params import ConfigError, ControllerParams, NetworksParams, SimParams, Vehicle
from quadnn.plugins import import_plugins
from quadnn.trajectory import TRAJECTORIES, make_trajectory
from quadnn.wind import Constant, Dryden, Gust, Sum, WindModel, make_wind
from quadnn.wind.dryden import SEVERITY_W20_KT

TURBULENCE = ["none", *SEVERITY_W20_KT]


@dataclass(frozen=True)
class PlantConf:
    """The FMU: its path (default: built from ``fmu/``) and model switches."""

    fmu: str | None = None  # path to a QuadrotorWind.fmu; null: built from the package's sources into the cache
    aero: bool = True  # blade-element wind model; false: the plant equals the controller model


@dataclass(frozen=True)
class GustConf:
    amplitude: list[float] = field(default_factory=lambda: [0.0, 3.0, 0.0])  # m/s, inertial peak
    start: float = 12.0  # s
    duration: float = 2.0  # s


@dataclass(frozen=True)
class WindConf:
    """Mean wind + Dryden turbulence + optional 1-cos gust, sinusoid and recorded profile (summed)."""

    speed: float = 0.0  # m/s, mean wind speed
    direction: float = 0.0  # deg, from e1 toward e2 (the wind blows toward this heading)
    turbulence: str = "none"  # none | light | moderate | severe (MIL-F-8785C W20 = 15/30/45 kt)
    turbulence_spec: str = "mil-f-8785c"  # or mil-hdbk-1797
    altitude: float = 10.0  # m, for the Dryden length scales
    gust: GustConf | None = None
    extra: list[Any] = field(default_factory=list)  # more models as {kind: ..., ...}, e.g. csv, sinusoid

    def model(self) -> WindModel:
        if not (math.isfinite(self.speed) and self.speed >= 0):
            raise ConfigError(f"wind.speed = {self.speed!r}: must be >= 0 (m/s)")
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
            except (KeyError, TypeError, ValueError, FileNotFoundError) as exc:
                raise ConfigError(f"wind.extra[{i}]: {exc}") from None
        return parts[0] if len(parts) == 1 else Sum(parts)


@dataclass(frozen=True)
class TrajectoryConf:
    """A registry name from :mod:`quadnn.trajectory` and the builder's keyword arguments."""

    name: str = "figure8"
    params: dict[str, Any] = field(default_factory=dict)

    def build(self):
        if self.name not in TRAJECTORIES:
            raise ConfigError(f"trajectory.name = {self.name!r}: allowed {sorted(TRAJECTORIES)}")
        try:
            return make_trajectory(self.name, **dict(self.params))
        except TypeError as exc:
            import inspect

            allowed = list(inspect.signature(TRAJECTORIES[self.name]).parameters)
            raise ConfigError(f"trajectory.params for {self.name!r}: {exc}; allowed {allowed}") from None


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


def schema() -> DictConfig:
    """The structured schema as a writable DictConfig (frozen dataclasses would be read-only)."""
    node = OmegaConf.structured(Config)

    def unfreeze(n) -> None:
        OmegaConf.set_readonly(n, False)
        if isinstance(n, DictConfig):
            for k in n.keys():
                child = n._get_node(k)
                if isinstance(child, DictConfig):
                    unfreeze(child)

    unfreeze(node)
    return node


def register() -> None:
    """Register ``config_schema`` with Hydra's ConfigStore (idempotent)."""
    from hydra.core.config_store import ConfigStore

    ConfigStore.instance().store(name="config_schema", node=schema())


@dataclass(frozen=True)
class PlantSpec:
    """The one way to name the plant: an FMU file (None: the package's, built on demand) and its parameters."""

    fmu: str | None
    params: dict[str, Any]  # FMU parameter values by name (the vehicle's, dt_internal, aero)


@dataclass(frozen=True)
class Run:
    """A validated run description: what :func:`quadnn.simulation.fly` flies.

    Built once by :func:`build`; ``dataclasses.replace(run, trajectory=...)`` swaps a part (e.g.
    a trajectory with a batch shape, which no config file can express).
    """

    cfg: Config
    vehicle: Vehicle
    controller: ControllerParams
    networks: NetworksParams  # resolved: each network its architecture's parameter dataclass
    sim: SimParams
    trajectory: Callable
    wind: WindModel
    plant: PlantSpec

    @property
    def name(self) -> str:
        return self.cfg.name


def build(cfg: DictConfig | Config) -> Run:
    """Turn a config into a validated :class:`Run`; raises ConfigError naming the key.

    The only place configs are validated. ``cfg.plugins`` are imported first, so that names
    registered there (controllers, architectures, activations, winds, trajectories) resolve.
    """
    import_plugins(list((cfg.get("plugins") if isinstance(cfg, DictConfig) else cfg.plugins) or []))
    c: Config = OmegaConf.to_object(cfg) if isinstance(cfg, DictConfig) else cfg  # type: ignore[assignment]
    c.vehicle.validate()
    c.controller.validate()
    networks = c.network.resolve()
    c.sim.validate()
    if c.plant.fmu is not None and not Path(c.plant.fmu).exists():
        raise ConfigError(f"plant.fmu = {c.plant.fmu!r}: no such file")
    trajectory = c.trajectory.build()
    wind = c.wind.model()
    params = {**c.vehicle.fmu_params(), "dt_internal": c.sim.dt_internal, "aero": c.plant.aero}
    return Run(c, c.vehicle, c.controller, networks, c.sim, trajectory, wind, PlantSpec(c.plant.fmu, params))


def flatten(cfg: DictConfig | Config, prefix: str = "") -> dict[str, Any]:
    """The resolved config as flat ``a.b.c`` columns (lists as strings) for the summary row."""
    node = OmegaConf.structured(cfg) if not isinstance(cfg, DictConfig) else cfg
    data = OmegaConf.to_container(node, resolve=True)
    columns: dict[str, Any] = {}

    def walk(d, p):
        if isinstance(d, dict):
            for k, v in d.items():
                walk(v, f"{p}{k}.")
        elif isinstance(d, list):
            columns[p[:-1]] = str(d)
        else:
            columns[p[:-1]] = d

    walk(data, prefix)
    return columns
