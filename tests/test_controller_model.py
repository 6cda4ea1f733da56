"""The controller keeps its own vehicle model (quadnn/controllers/model.py): a mismatch is an
override, and its effects on the geometric and the adaptive controller have closed forms."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from omegaconf import OmegaConf

from quadnn.config import build, schema
from quadnn.controllers.model import believed, rotor_constants
from quadnn.params import ConfigError, ControllerModel, Vehicle
from quadnn.plant import Plant
from quadnn.simulation import fly

M_TRUE, M_MODEL, G = 5.0, 4.34, 9.81


def _run(controller: str, duration: float, *extra: str):
    """A level hover of the heavier vehicle. On the compiled backend's C loop: each controller's
    one-vehicle artifact is built for tests/test_compiled.py anyway (the believed mass is a value, not
    structure), and 25 s of the adaptive hover eager took ~90 s of the suite; the backends' agreement
    is tests/test_compiled.py's and tests/test_native_loop.py's business."""
    over = [f"controller.name={controller}", "trajectory.name=hover", "wind.speed=0", "plant.aero=false",
            f"vehicle.m={M_TRUE}", f"controller.model.m={M_MODEL}", f"sim.duration={duration}", "sim.transient=0",
            "sim.backend=compiled", *extra]  # fmt: skip
    return build(OmegaConf.merge(schema(), OmegaConf.from_dotlist(over)))


@pytest.mark.parametrize("vehicle", [Vehicle(), Vehicle(r_p=0.12, chord=0.02, N_b=3, theta_0=0.2, C_D0=0.01)])
def test_the_rotor_constants_are_the_fmus_to_the_bit(fmu_path, vehicle):
    with Plant(fmu_path, params=vehicle.fmu_params()) as p:
        p.reset()
        assert tuple(p.get(["C_T_prime", "C_TQ"])) == rotor_constants(vehicle)


def test_the_model_defaults_to_the_vehicle_and_overrides_field_by_field():
    v = Vehicle()
    mine, CT, CTQ = believed(v, ControllerModel())
    assert mine is v and (CT, CTQ) == rotor_constants(v)
    mine, CT, CTQ = believed(v, ControllerModel(m=4.0, J=(0.1, 0.1, 0.2), C_T_prime=1.2e-5))
    assert mine == dataclasses.replace(v, m=4.0, J=(0.1, 0.1, 0.2)) and CT == 1.2e-5 and CTQ == rotor_constants(v)[1]


@pytest.mark.slow
def test_the_geometric_hover_offset_under_a_mass_mismatch_is_the_closed_form():
    # level hover, aero off: the plant's m1 x'' = m1 g - f, the controller's f = k_x e + k_v e' + m0 g (eq. A)
    # with k_x = 16 m0 (gains per kg of the mass it believes): the offset is (m1 - m0) g / (16 m0) = 0.0932 m
    res = fly(_run("geometric", 8.0))
    ez = res.timeseries["ex_3"].to_numpy()
    assert ez[-1] == pytest.approx((M_TRUE - M_MODEL) * G / (16.0 * M_MODEL), rel=1e-3)


@pytest.mark.slow
def test_the_adaptive_estimate_converges_to_the_unmodelled_weight():
    # the position network's estimate of Delta_1 along e3 tends to -(m1 - m0) g = -6.47 N (the controller's
    # model lacks that weight) and the offset of the geometric controller goes away
    res = fly(_run("adaptive", 25.0))
    ts = res.timeseries
    assert ts["Delta1_bar_3"].iloc[-1] == pytest.approx(-(M_TRUE - M_MODEL) * G, rel=0.05)
    assert abs(ts["ex_3"].iloc[-1]) < 0.05 * (M_TRUE - M_MODEL) * G / (16.0 * M_MODEL)
    assert np.all(np.diff(ts["Delta1_bar_3"].to_numpy()[2500::2500]) < 0)  # monotone approach, no oscillation


@pytest.mark.parametrize(
    ("override", "message"),
    [("controller.model.m=-1", r"controller.model.m = -1"), ("controller.model.C_TQ=0", r"controller.model.C_TQ = 0"),
     ("controller.model.J=[1,2]", r"controller.model.J = \[1.0, 2.0\]: must be 3 values")],
)  # fmt: skip
def test_a_bad_model_fails_before_flight_naming_the_key(override, message):
    with pytest.raises(ConfigError, match=message):
        build(OmegaConf.merge(schema(), OmegaConf.from_dotlist([override])))
