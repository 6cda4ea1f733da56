"""The FMI 3.0 FMU (QuadrotorWind3.fmu): the same model with arrays, Model Exchange and Co-Simulation.

Expected values: the FMI 2.0 FMU's, from the same C physics (fmi3.c maps every call onto fmi2.c),
so trajectories agree bit for bit where both are stepped the same way, and to the solver's
round-off in Model Exchange.
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from quadnn.config import Config, GustConf, PlantConf, WindConf, build
from quadnn.params import ConfigError, SimParams
from quadnn.plant import Plant, Plant3, default_fmu_path
from quadnn.simulation import fly


@pytest.fixture(scope="module")
def fmu3():
    return default_fmu_path(3)


def test_fmpy_validates_the_fmi3_fmu_and_it_has_arrays(fmu3):
    assert validate_fmu(str(fmu3)) == []
    md = read_model_description(str(fmu3))
    assert md.fmiVersion == "3.0" and md.coSimulation is not None and md.modelExchange is not None
    dims = {v.name: [int(d.start) for d in v.dimensions] for v in md.modelVariables}
    assert dims["x"] == [3] and dims["R"] == [3, 3] and dims["Omega"] == [3] and dims["omega"] == [4]
    assert dims["der(R)"] == [3, 3] and dims["m"] == []
    assert dims["dvw"] == [4, 3]  # the hubs' wind offsets (docs/model.md section 11): rotor by row
    assert md.guid == read_model_description(str(default_fmu_path(2))).guid  # one variable table, one token


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_fmi3_trajectories_equal_the_fmi2_ones(fmu3, fmi_type):
    # tumbling in a wind, 3 s; Co-Simulation: the same CF4 steps, bit for bit; Model Exchange: the
    # same derivatives through CVode, equal to round-off (measured 0 and < 1e-12)
    starts = {"Omega0_1": 1.0, "Omega0_2": 2.0, "Omega0_3": 3.0, "vw_1": 4.0}
    r2 = simulate_fmu(str(default_fmu_path(2)), fmi_type=fmi_type, stop_time=3.0, start_values=starts,
                      output=["x_1", "x_2", "x_3", "R_12"])  # fmt: skip
    starts3 = {"Omega0": [1.0, 2.0, 3.0], "vw": [4.0, 0.0, 0.0]}
    r3 = simulate_fmu(str(fmu3), fmi_type=fmi_type, stop_time=3.0, start_values=starts3, output=["x", "R"])
    x2 = np.stack([r2["x_1"], r2["x_2"], r2["x_3"]], -1)
    tol = 0.0 if fmi_type == "CoSimulation" else 1e-12
    np.testing.assert_allclose(r3["x"], x2, rtol=0, atol=tol)
    np.testing.assert_allclose(r3["R"].reshape(-1, 9)[:, 1], r2["R_12"], rtol=0, atol=tol)
    assert np.abs(x2[-1]).max() > 1.0  # it moved


@pytest.mark.slow
def test_quadnn_flies_the_fmi3_fmu_with_a_config_switch_and_gets_the_fmi2_flight():
    wind = WindConf(speed=8.0, turbulence="light", gust=GustConf(start=0.5))
    series = {}
    for v in (2, 3):
        run = build(Config(plant=PlantConf(fmi=v), wind=wind, sim=SimParams(duration=2.0, transient=0.5)))
        res = fly(run, batch=2, seeds=[0, 1])
        assert list(res.summary["status"]) == ["ok", "ok"]
        series[v] = res.timeseries.select_dtypes("number").to_numpy()
    np.testing.assert_array_equal(series[3], series[2])  # bit for bit, every logged column


def test_plant3_sets_parameters_and_snapshots_like_plant(fmu3):
    with Plant(default_fmu_path(2)) as p2, Plant3(fmu3) as p3:
        for p in (p2, p3):
            p.reset(params={"m": 4.6, "J_22": 0.09, "aero": True}, Omega0=[0.3, -0.2, 0.1], v0=[1.0, 0.0, 0.0])
        np.testing.assert_array_equal(p3.get(["omega_hover"]), p2.get(["omega_hover"]))
        omega, wind = [880.0, 900.0, 870.0, 890.0], [5.0, 1.0, 0.0]
        for _ in range(50):
            a, b = p2.step(omega, wind, 0.01), p3.step(omega, wind, 0.01)
        np.testing.assert_array_equal(b, a)
        dvw = np.linspace(-1.5, 2.0, 12)  # each rotor in its own air: the same through the (4, 3) array
        for _ in range(10):
            a, b = p2.step(omega, wind, 0.01, dvw), p3.step(omega, wind, 0.01, dvw)
        np.testing.assert_array_equal(b, a)
        assert not np.array_equal(p2.step(omega, wind, 0.01, 0 * dvw), p3.step(omega, wind, 0.01, dvw))
        snap = p3.snapshot()
        first = p3.step([880.0] * 4, [0.0, 0.0, 0.0], 0.01).copy()
        p3.restore(snap)
        np.testing.assert_array_equal(p3.step([880.0] * 4, [0.0, 0.0, 0.0], 0.01), first)


def test_the_fmi_switch_is_checked():
    with pytest.raises(ConfigError, match=r"plant\.fmi = 4: allowed \[2, 3\]"):
        build(Config(plant=PlantConf(fmi=4)))


def test_an_fmi3_fmu_given_by_path_is_accepted(fmu3):
    run = build(Config(plant=PlantConf(fmu=str(fmu3)), sim=SimParams(duration=0.1, transient=0.0)))
    assert fly(run).summary["status"].iloc[0] == "ok"


def test_fmi3_flies_motor_lag_and_mid_run_parameter_sets_as_fmi2(fmu3):
    # the tunable parameters through fmi3SetFloat64 between steps: two events on the eta array keep each
    # other (the array is filled from its current values); bit for bit the FMI 2.0 FMU's flight
    lag = {"tau_up": 0.04, "tau_down": 0.02, "omega_dot_max": 5e3}
    with Plant(default_fmu_path(2), params=lag) as p2, Plant3(fmu3, params=lag) as p3:
        outs = []
        for p in (p2, p3):
            p.reset()
            rows = []
            for k in range(60):
                if k == 10:
                    p.set({"eta_3": 0.7})
                if k == 30:
                    p.set({"eta_2": 0.9, "m": 5.0})
                rows.append(p.step([950.0, 900.0, 800.0, 990.0], [3.0, 0.0, 0.0], 0.01).copy())
            outs.append(np.array(rows))
        assert p3.get([f"eta_{j}" for j in "1234"]).tolist() == [1.0, 0.9, 0.7, 1.0]
    np.testing.assert_array_equal(outs[1], outs[0])
