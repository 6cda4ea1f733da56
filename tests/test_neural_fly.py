"""experiment=neural_fly: Neural-Fly's wind-tunnel flights (O'Connell et al., Science Robotics 2022)
as a preset; conf/experiment/neural_fly.yaml states what is theirs and what is assumed."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from quadnn.conf import CONF_DIR
from quadnn.config import build, compose_config
from quadnn.simulation import fly

TUNNEL = {"v0": 0.0, "v4_2": 4.2, "v8_5": 8.5, "v12_1": 12.1, "v8_5_sin": 8.5}


def test_the_trajectory_is_their_vertical_figure_eight():
    # x = 1.25 sin t, z = 0.75 sin 2t (up; e3 points down), y = 0, about 2 m up: their eq., exactly
    run = build(compose_config(["experiment=neural_fly"]))
    for t in (0.0, 0.7, 2.0, 5.5, 11.3):
        xd = run.trajectory(t)[0][0].numpy()
        np.testing.assert_allclose(xd, [1.25 * np.sin(t), 0.0, -2.0 - 0.75 * np.sin(2 * t)], rtol=0, atol=1e-12)


@pytest.mark.parametrize("tunnel", list(TUNNEL))
def test_each_wind_condition_is_theirs(tunnel):
    # 0, 4.2, 8.5, 12.1 m/s and 8.5 + 2.4 sin t, along e2 (the assumed fan direction), laminar
    run = build(compose_config(["experiment=neural_fly", f"tunnel={tunnel}"]))
    sampler, field = run.wind.realise(0.002, [np.random.default_rng(0)])
    assert field is None
    for t in (0.0, 1.0, 2.5, 7.0):
        speed = TUNNEL[tunnel] + (2.4 * np.sin(t) if tunnel.endswith("sin") else 0.0)
        np.testing.assert_allclose(sampler(t)[0], [0.0, speed, 0.0], rtol=0, atol=1e-12)


def test_the_grid_is_every_controller_of_the_comparison_at_every_condition():
    params = yaml.safe_load((CONF_DIR / "experiment" / "neural_fly.yaml").read_text())["hydra"]["sweeper"]["params"]
    compare = yaml.safe_load((CONF_DIR / "experiment" / "compare.yaml").read_text())["hydra"]["sweeper"]["params"]
    assert params["variant"] == compare["variant"]
    assert params["tunnel"].split(",") == list(TUNNEL)
    assert params["sim.seed"] == "range(0,5)"


@pytest.mark.slow
def test_the_vehicle_and_its_attitude_gains_are_the_paper_airframe_scaled():
    # J scales as m d_h^2 (conf/vehicle/neural_fly.yaml), and kR, kOmega with J so that the attitude
    # loop's poles sqrt(kR / J) stay the paper's; 1e-3: the yaml's four significant digits
    paper, nf = (build(compose_config(c)) for c in ([], ["experiment=neural_fly"]))
    pv, v = paper.vehicle, nf.vehicle
    scale = (v.m / pv.m) * (v.d_h / pv.d_h) ** 2
    np.testing.assert_allclose(v.J, np.asarray(pv.J) * scale, rtol=1e-3)
    for gain in ("kR", "kOmega"):
        np.testing.assert_allclose(getattr(nf.controller.gains, gain), getattr(paper.controller.gains, gain) * scale,
                                   rtol=1e-3)  # fmt: skip
    assert v.tau_up == 0.0125 and v.tau_down == 0.025  # the Iris motors


def test_the_vehicle_hovers_at_900_rad_s_with_a_thrust_to_weight_of_2_25(fmu_path):
    # hover: 4 C_T' w^2 = m g with the FMU's own thrust constant C_T' (N s^2); the yaml's stated figures
    from quadnn.plant import Plant

    v = build(compose_config(["experiment=neural_fly"])).vehicle
    with Plant(fmu_path, params=v.fmu_params()) as p:
        p.reset()
        ct = float(p.get(["C_T_prime"])[0])
    assert np.sqrt(v.m * v.g / (4 * ct)) == pytest.approx(900.0, rel=0.005)
    assert 4 * ct * v.omega_max**2 / (v.m * v.g) == pytest.approx(2.25, abs=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["geometric", "l1"])
def test_a_short_flight_at_the_strongest_wind_flies_through_the_sensors(variant):
    # 3 s at 12.1 m/s on the Python loop, indoor sensing (EKF): it flies, the estimate stays close
    run = build(compose_config(["experiment=neural_fly", f"variant={variant}", "tunnel=v12_1", "sim.duration=3",
                                "sim.transient=1", "sim.backend=eager"]))  # fmt: skip
    s = fly(run).summary.iloc[0]
    assert s["status"] == "ok", s["reason"]
    assert 0.0 < s["mean_ex"] < 1.0 and s["est_rmse_x"] < 0.01
