"""conf/model_error/: the controller's model error as a config group, relative to whichever vehicle
preset is chosen (the ``${scale:x,f}`` resolver of quadnn.config), flown by experiment=robustness_model."""

from __future__ import annotations

import pytest

from quadnn.config import build, compose_config, scale
from quadnn.params import ConfigError
from quadnn.simulation import fly

G = 9.81


@pytest.mark.slow
@pytest.mark.parametrize(("vehicle", "m", "J"), [("paper", 4.34, (0.0820, 0.0845, 0.1377)), ("neural_fly", None, None)])
@pytest.mark.parametrize(("group", "f"), [("plus30", 1.3), ("minus30", 0.7)])
def test_mass_and_inertia_errors_scale_the_chosen_vehicles_values(vehicle, m, J, group, f):
    # conf/vehicle/paper.yaml: m 4.34 kg, J (0.0820, 0.0845, 0.1377) kg m^2; for neural_fly the vehicle's own values
    run = build(compose_config([f"vehicle={vehicle}", f"model_error=mass_{group}"]))
    m = run.cfg.vehicle.m if m is None else m
    assert run.cfg.controller.model.m == pytest.approx(f * m, rel=1e-15) and run.cfg.controller.model.J is None
    run = build(compose_config([f"vehicle={vehicle}", f"model_error=inertia_{group}"]))
    J = run.cfg.vehicle.J if J is None else J
    assert tuple(run.cfg.controller.model.J) == pytest.approx(tuple(f * j for j in J), rel=1e-15)
    assert run.cfg.controller.model.m is None  # only the inertia is wrong


@pytest.mark.slow
def test_payload_and_rotor_fault_are_plant_events_at_ten_seconds():
    # 500 Hz control: t = 10 s is period ceil(10 * 500) = 5000 (quadnn.events); payload m -> 1.25 * 4.34 kg
    run = build(compose_config(["model_error=payload"]))
    assert run.events.periods == (5000,) and run.events.values[0] == pytest.approx({"m": 1.25 * 4.34})
    assert run.cfg.controller.model.m is None  # the controller is not told
    run = build(compose_config(["model_error=rotor_fault"]))
    assert run.events.periods == (5000,) and run.events.values[0] == {"eta_3": 0.7}
    run = build(compose_config(["model_error=thrust_minus20"]))
    assert tuple(run.cfg.vehicle.eta) == (0.8,) * 4 and not run.events


@pytest.mark.slow
def test_the_geometric_hover_offset_under_the_thrust_error_is_the_closed_form():
    # level hover, aero off, no wind: the plant's m x'' = m g - 0.8 f (eta = 0.8 on every rotor), the
    # controller's f = k_x e + m g (eq. A, k_x = 16 m: gains per kg); at rest 0.8 (16 m e + m g) = m g,
    # so e = (1 / 0.8 - 1) g / 16 = 0.15328 m, whatever the mass
    over = ["model_error=thrust_minus20", "controller=geometric", "trajectory=hover", "wind=none", "plant.aero=false",
            "sim.duration=8", "sim.transient=0"]  # fmt: skip
    ez = fly(build(compose_config(over))).timeseries["ex_3"].to_numpy()
    assert ez[-1] == pytest.approx((1 / 0.8 - 1) * G / 16.0, rel=1e-3)


def test_scale_refuses_what_is_not_a_number():
    assert scale(2, 1.5) == 3.0 and scale([1, 2], 0.5) == [0.5, 1.0]
    for bad in ("abc", True, ["x"]):
        with pytest.raises(ConfigError, match="scale takes a number"):
            scale(bad, 2.0)
