"""Run descriptions for tests: a validated :class:`quadnn.config.Run` from a few named parts."""

from __future__ import annotations

import dataclasses
from typing import Any

from quadnn.config import Config, PlantConf, Run, build
from quadnn.params import ControllerParams, GeometricGains, NetworksParams, SimParams, Vehicle


def make_run(
    controller: str = "adaptive",
    *,
    trajectory: Any = None,
    wind: Any = None,
    sim: SimParams | None = None,
    vehicle: Vehicle | None = None,
    gains: GeometricGains | None = None,
    network: NetworksParams | None = None,
    aero: bool = True,
    options: dict | None = None,
    acceleration: str = "measured",
    events: list | None = None,
) -> Run:
    """``build`` of a Config with these parts; ``trajectory`` and ``wind`` objects replace the built ones."""
    cfg = Config(
        vehicle=vehicle or Vehicle(),
        controller=ControllerParams(
            name=controller, gains=gains or GeometricGains(), options=options or {}, acceleration=acceleration
        ),
        network=network or NetworksParams(),
        sim=sim or SimParams(),
        plant=PlantConf(aero=aero),
        events=list(events or []),
    )
    run = build(cfg)
    return dataclasses.replace(run, trajectory=trajectory or run.trajectory, wind=wind or run.wind)
