"""Motor dynamics, rotor efficiency and tunable parameters in the FMU (docs/model.md section 9).

The expected numbers are closed forms of eq. motor (a first-order lag with a slew limit, under a
held command) and of eqs. E3/E4 with the efficiency ``eta_j`` (the simplified model, ``aero``
off, where thrust is ``eta_j C'_T omega_j^2`` exactly).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from flights import make_run
from quadnn import layout
from quadnn.config import WindConf
from quadnn.params import SimParams, Vehicle
from quadnn.plant import Plant, PlantError
from quadnn.simulation import fly
from quadnn.trajectory import hover

H = 0.002  # s, the control period the loop uses
OMR = layout.OUT["omega_r"]
W = layout.OUTPUT_INDEX


def _lag(w0: float, c: float, tau: float, t: np.ndarray, slew: float = 0.0) -> np.ndarray:
    """Eq. motor's closed form under a held command ``c`` from ``w0`` (written here independently
    of quadrotor.c: a ramp at ``slew`` until |e| = slew tau, then the exponential)."""
    e, sg = abs(c - w0), math.copysign(1.0, c - w0)
    if slew > 0 and e > slew * tau:
        t1 = (e - slew * tau) / slew
        rem = np.where(t <= t1, e - slew * t, slew * tau * np.exp(-(t - t1) / tau))
    else:
        rem = e * np.exp(-t / tau)
    return c - sg * rem


def _steps(plant: Plant, omega: float, n: int, vw=(0.0, 0.0, 0.0)) -> np.ndarray:
    return np.array([plant.step([omega] * 4, vw, H).copy() for _ in range(n)])


@pytest.mark.parametrize("dt_internal", [1e-3, 2.5e-4])
def test_a_rotor_step_follows_one_minus_exp_up_and_down(fmu_path, dt_internal):
    # tau_up 0.05 s, tau_down 0.02 s (the RotorS Iris ratio); up by 150 rad/s, then down by 300
    tau_up, tau_down = 0.05, 0.02
    with Plant(fmu_path, params={"tau_up": tau_up, "tau_down": tau_down, "dt_internal": dt_internal}) as p:
        out0 = p.reset()
        w0 = out0[OMR][0]
        assert w0 == p.get(["omega_hover"])[0]  # the rotors start at this vehicle's hover command
        t = H * np.arange(1, 101)
        up = _steps(p, w0 + 150.0, 100)[:, OMR]
        w1 = up[-1, 0]
        down = _steps(p, w0 - 150.0, 100)[:, OMR]
    # the rotor speed is exact at every step size (the closed form at the stage times): round-off only
    np.testing.assert_allclose(up, np.repeat(_lag(w0, w0 + 150.0, tau_up, t)[:, None], 4, 1), rtol=1e-13)
    np.testing.assert_allclose(down, np.repeat(_lag(w1, w0 - 150.0, tau_down, t)[:, None], 4, 1), rtol=1e-13)
    assert up[49, 0] - w0 == pytest.approx(150.0 * (1 - math.exp(-2.0)), rel=1e-12)  # t = 2 tau_up


def test_the_slew_limit_ramps_until_the_lag_takes_over(fmu_path):
    # |e| / tau = 400 / 0.05 = 8000 rad/s^2 > 3000: a ramp for (400 - 150) / 3000 = 83 ms, then exp
    with Plant(fmu_path, params={"tau_up": 0.05, "tau_down": 0.05, "omega_dot_max": 3000.0}) as p:
        w0 = p.reset()[OMR][0]
        got = _steps(p, w0 + 400.0, 150)[:, OMR][:, 0]
    t = H * np.arange(1, 151)
    np.testing.assert_allclose(got, _lag(w0, w0 + 400.0, 0.05, t, slew=3000.0), rtol=1e-13)
    assert got[9] - w0 == pytest.approx(3000.0 * 0.02, rel=1e-12)  # on the ramp at 20 ms


def test_the_vertical_velocity_under_lag_converges_to_its_closed_form_at_fourth_order(fmu_path):
    # aero off: level vehicle, equal rotors, thrust 4 C'_T omega(t)^2 with omega = c - e exp(-t/tau):
    # v_3(t) = g t - (4 C'_T / m) [c^2 t - 2 c e tau (1 - exp(-t/tau)) + e^2 tau / 2 (1 - exp(-2 t / tau))]
    tau, T = 0.03, 0.2
    errs = []
    for dt in (2e-3, 1e-3):
        with Plant(fmu_path, params={"tau_up": tau, "aero": False, "dt_internal": dt}) as p:
            w0 = p.reset()[OMR][0]
            C, m, g = (*p.get(["C_T_prime"]), 4.34, 9.81)
            c = w0 + 200.0
            v3 = _steps(p, c, int(round(T / H)))[-1, W["v_3"]]
        e = c - w0
        integral = (
            c * c * T - 2 * c * e * tau * (1 - math.exp(-T / tau)) + e * e * tau / 2 * (1 - math.exp(-2 * T / tau))
        )
        exact = g * T - 4 * C / m * integral
        errs.append(abs(v3 - exact))
    assert errs[0] < 1e-9 * abs(exact)  # CF4 at 2 ms: its local error on exp(-t / 30 ms) is tiny
    assert 10 < errs[0] / errs[1] < 22  # ~16 = 2^4: the rigid body keeps CF4's order


def test_zero_time_constants_are_the_instant_rotors_bit_for_bit(fmu_path):
    # explicit zeros equal the defaults and the command equals the rotor speed after each step
    rng = np.random.default_rng(3)
    om = (880 + 200 * rng.normal(size=(30, 4))).clip(0.0, 1400.0)  # inside the ESC range
    vw = 5 * rng.normal(size=(30, 3))
    runs = []
    for params in ({}, {"tau_up": 0.0, "tau_down": 0.0, "omega_dot_max": 0.0}):
        with Plant(fmu_path, params=params) as p:
            p.reset()
            runs.append(np.array([p.step(om[k], vw[k], H).copy() for k in range(30)]))
    assert np.array_equal(runs[0], runs[1])
    assert np.array_equal(runs[0][:, OMR], om)


def test_the_esc_range_clips_the_command_in_the_plant(fmu_path):
    with Plant(fmu_path, params={"omega_min": 100.0, "omega_max": 900.0}) as p:
        p.reset()
        out = p.step([50.0, 950.0, 500.0, 900.0], [0.0, 0.0, 0.0], H)
        assert out[OMR].tolist() == [100.0, 900.0, 500.0, 900.0]


def test_model_exchange_integrates_the_lag_as_cosimulation_does(fmu_path):
    # a command step at 0.1 s; CVode on ME vs the closed form in CS (5e-4 internal steps)
    tau, t_step, T = 0.04, 0.1, 0.4
    with Plant(fmu_path) as p:
        w0 = p.reset()[OMR][0]
    c1 = w0 + 120.0
    names = [f"omega_{j}" for j in "1234"] + ["vw_1", "vw_2", "vw_3"]
    rows = [(0.0, *[w0] * 4, 3.0, 0.0, 0.0), (t_step, *[w0] * 4, 3.0, 0.0, 0.0),
            (t_step, *[c1] * 4, 3.0, 0.0, 0.0), (T, *[c1] * 4, 3.0, 0.0, 0.0)]  # fmt: skip
    inp = np.array(rows, dtype=[("time", float)] + [(n, float) for n in names])
    outputs = ["omega_r_1", "x_1", "v_3"]
    me = simulate_fmu(str(fmu_path), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10,
                      stop_time=T, output_interval=0.01, input=inp, output=outputs,
                      start_values={"tau_up": tau, "tau_down": tau})  # fmt: skip
    with Plant(fmu_path, params={"tau_up": tau, "tau_down": tau, "dt_internal": 5e-4}) as p:
        p.reset()
        cs = [p.step([w0 if k * 0.01 < t_step - 1e-12 else c1] * 4, [3.0, 0.0, 0.0], 0.01).copy() for k in range(40)]
    cs = np.array(cs)
    i = np.searchsorted(np.round(me["time"], 9), np.round(0.01 * np.arange(1, 41), 9))
    np.testing.assert_allclose(me["omega_r_1"][i], cs[:, W["omega_r_1"]], rtol=1e-7)
    np.testing.assert_allclose(me["v_3"][i], cs[:, W["v_3"]], rtol=1e-5, atol=1e-7)
    assert cs[-1, W["omega_r_1"]] - w0 == pytest.approx(120.0 * (1 - math.exp(-(T - t_step) / tau)), rel=1e-9)


def test_rotor_efficiency_gives_the_closed_form_thrust_and_moment(fmu_path):
    # aero off: T_j = eta_j C'_T w^2, Q_j = eta_j C_TQ C'_T w^2 (eqs. E3, E4); with eta_1 = 0.7 at a
    # common speed w the pitch moment is d_h (T_1 - T_3) = -0.3 d_h C'_T w^2 and the yaw moment
    # -sum_j (-1)^(j+1) Q_j = -(Q_1 - Q_2 + Q_3 - Q_4) = 0.3 C_TQ C'_T w^2 (docs/model.md sections 1, 3)
    eta = [0.7, 1.0, 1.0, 1.0]
    with Plant(fmu_path, params={"aero": False, **{f"eta_{j + 1}": e for j, e in enumerate(eta)}}) as p:
        p.reset()
        C, CTQ = p.get(["C_T_prime", "C_TQ"])
        w = 900.0
        out = p.evaluate([w] * 4, [0.0, 0.0, 0.0])
    Tn = C * w * w
    np.testing.assert_allclose(out[layout.OUT["T"]], [0.7 * Tn, Tn, Tn, Tn], rtol=1e-15)
    np.testing.assert_allclose(out[layout.OUT["Q"]], CTQ * np.array([0.7 * Tn, Tn, Tn, Tn]), rtol=1e-15)
    M = out[layout.OUT["M"]]
    assert M[0] == pytest.approx(0.0, abs=1e-12)
    assert M[1] == pytest.approx(0.315 * (0.7 - 1.0) * Tn, rel=1e-12)
    assert M[2] == pytest.approx(0.3 * CTQ * Tn, rel=1e-12)
    assert out[W["F_3"]] == pytest.approx(4.34 * 9.81 - 3.7 * Tn, rel=1e-12)  # body level: F = m g e3 - f e3
    # the true disturbance is the fault: Delta1 = U' - U = (m g - 4 T_n) e3 - (m g - 3.7 T_n) e3
    assert out[W["Delta1_3"]] == pytest.approx(-0.3 * Tn, rel=1e-12)


def test_efficiency_scales_the_blade_element_rotor_and_zero_stops_it(fmu_path):
    vw = [6.0, -2.0, 1.0]
    with Plant(fmu_path) as p:
        p.reset()
        nominal = p.evaluate([880.0] * 4, vw).copy()
    for eta in (0.7, 0.0):
        with Plant(fmu_path, params={"eta_2": eta}) as p:
            p.reset()
            out = p.evaluate([880.0] * 4, vw)
            assert out[W["T_2"]] == pytest.approx(eta * nominal[W["T_2"]], rel=1e-15, abs=0.0)
            assert out[W["Q_2"]] == pytest.approx(eta * nominal[W["Q_2"]], rel=1e-15, abs=0.0)
            assert out[W["T_1"]] == nominal[W["T_1"]]  # the others untouched


def test_tunable_parameters_act_from_the_next_step_and_fixed_ones_are_refused(fmu_path):
    # aero off, so that the sinking vehicle's thrust stays 4 C'_T w^2 = 4.34 g: dv_3/dt = g (1 - 4.34/5.2)
    with Plant(fmu_path, params={"aero": False}) as p:
        p.reset()
        w = p.get(["omega_hover"])[0]
        a = _steps(p, w, 5)
        p.set({"m": 5.2})  # a payload: the hover speed follows, the vehicle sinks from the next step
        assert p.get(["omega_hover"])[0] == pytest.approx(w * math.sqrt(5.2 / 4.34), rel=1e-14)
        b = _steps(p, w, 5)
        assert abs(a[-1, W["v_3"]]) < 1e-12
        assert b[0, W["v_3"]] == pytest.approx(H * 9.81 * (1 - 4.34 / 5.2), rel=1e-12)
        with pytest.raises(PlantError, match="parameter r_p is fixed after initialisation"):
            p.set({"r_p": 0.2})
        with pytest.raises(PlantError, match="omega_min = 1000 must be <= omega_max = 900"):
            p.set({"omega_max": 900.0, "omega_min": 1000.0})
        assert p.get(["omega_max", "omega_min"]).tolist() == [1400.0, 0.0]  # a refused set changes nothing


@pytest.mark.parametrize(
    ("name", "value", "message"),
    [
        ("tau_up", -0.01, r"tau_up = -0.01 is outside \[0, 10\]"),
        ("tau_down", float("nan"), "tau_down = nan is not finite"),
        ("eta_3", 1.5, r"eta_3 = 1.5 is outside \[0, 1\]"),
        ("omega_dot_max", -1.0, r"omega_dot_max = -1 is outside"),
    ],
)
def test_the_fmu_refuses_bad_motor_parameters(fmu_path, name, value, message):
    with Plant(fmu_path) as p:
        with pytest.raises(PlantError, match=message):
            p.reset({name: value})


def test_the_model_description_declares_the_rotor_states(fmu_path):
    md = read_model_description(str(fmu_path))
    by = {v.name: v for v in md.modelVariables}
    assert md.numberOfContinuousStates == 22
    assert by["der(omega_r_2)"].derivative is by["omega_r_2"]
    assert by["tau_up"].variability == "tunable" and by["r_p"].variability == "fixed"


def test_libcosim_flies_the_lagged_fmu_through_a_mid_run_parameter_set(fmu_path):
    # libcosim (another importer): motor lag from the initial values, and a rotor fault set by its override
    # manipulator after 10 steps (fmi2SetReal of a tunable parameter between steps); fmpy with
    # Plant.set at the same step is the reference (same binary, same arithmetic)
    cosim = pytest.importorskip("libcosimpy.CosimExecution")  # an optional dependency: imported here
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    md = read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    with Plant(fmu_path, params={"tau_up": 0.05, "tau_down": 0.05}) as p:
        w0 = p.reset()[OMR][0]
        ref = []
        for k in range(30):
            if k == 10:
                p.set({"eta_2": 0.5})
            ref.append(p.step([w0 + 100.0] * 4, [2.0, 0.0, 0.0], 0.01)[: layout.N_STATES].copy())
    ex = cosim.CosimExecution.from_step_size(step_size=int(1e7))  # 10 ms
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu_path), instance_name="quadrotor"))
    obs, man = CosimObserver.create_last_value(), CosimManipulator.create_override()
    ex.add_observer(obs)
    ex.add_manipulator(manipulator=man)
    for name, value in [("tau_up", 0.05), ("tau_down", 0.05), *[(f"omega_{j}", w0) for j in "1234"], ("vw_1", 2.0)]:
        ex.real_initial_value(idx, vr[name], float(value))
    refs = [vr[n] for n in layout.STATES]
    got = []
    for k in range(30):
        if k == 0:
            man.slave_real_values(idx, [vr[f"omega_{j}"] for j in "1234"], [w0 + 100.0] * 4)
        if k == 10:
            man.slave_real_values(idx, [vr["eta_2"]], [0.5])
        assert ex.step(1)
        got.append(obs.last_real_values(idx, refs))
    got, ref = np.array(got), np.array(ref)
    assert abs(got[-1, W["Omega_1"]]) > 1e-2  # the fault on rotor 2 rolls the vehicle: not a trivial agreement
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9)


@pytest.mark.slow
def test_a_hover_with_lag_holds_and_the_log_keeps_states_and_commands_apart():
    # the geometric controller hovering in a 4 m/s wind on the paper_motors vehicle (tau 0.05 s): it
    # settles, and every logged row k+1 holds the rotor state that eq. motor's closed form gives from
    # row k's state under row k's command (the command logged as omega_j, the state as omega_r_j)
    tau = 0.05
    run = make_run("geometric", trajectory=hover(), wind=WindConf(speed=4.0).model(),
                   sim=SimParams(duration=6.0, transient=3.0), vehicle=Vehicle(tau_up=tau, tau_down=tau))  # fmt: skip
    res = fly(run)
    ts = res.timeseries
    assert res.summary["status"].iloc[0] == "ok" and res.summary["max_ex"].iloc[0] < 0.05
    wr, wc = ts[[f"omega_r_{j}" for j in "1234"]].to_numpy(), ts[[f"omega_{j}" for j in "1234"]].to_numpy()
    predicted = wc[:-1] - (wc[:-1] - wr[:-1]) * math.exp(-H / tau)
    np.testing.assert_allclose(wr[1:], predicted, rtol=1e-12)
    assert np.abs(wc[:-1] - wr[:-1]).max() > 1.0  # the lag is visible: state and command differ
