"""Differential tests: FMU vs an independent solve_ivp reference, ME vs CS, fmpy vs libcosim."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from scipy.integrate import solve_ivp

import reference_model as ref
from quadnn.plant import STATE_NAMES, Plant

P = ref.Params()
OMEGA = np.array([885.0, 879.0, 882.0, 877.0])  # unequal: the vehicle yaws, rolls and drifts
WIND = np.array([4.0, -2.0, 1.0])
W0 = np.array([0.2, -0.1, 0.3])
V0 = np.array([0.5, 0.0, -0.2])
TIMES = np.arange(1, 201) * 0.01  # 2 s at a 10 ms communication step
RIGID = STATE_NAMES[:18]  # x, v, R, Omega: the rotor speeds that follow are the constant OMEGA here


def _cs_run(fmu_path, dt_internal=1e-3) -> np.ndarray:
    with Plant(fmu_path, params={"dt_internal": dt_internal}) as p:
        p.reset(v0=V0, Omega0=W0)
        return np.array([p.step(OMEGA, WIND, 0.01)[: len(RIGID)].copy() for _ in TIMES])


def _rel_err(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.linalg.norm(a - b, axis=1) / np.linalg.norm(b, axis=1)))


def test_cosimulation_matches_independent_solve_ivp_reference(fmu_path):
    y0 = np.concatenate([np.zeros(3), V0, np.eye(3).ravel(), W0])
    sol = solve_ivp(
        ref.rhs(P, OMEGA, WIND),
        (0, TIMES[-1]),
        y0,
        method="DOP853",
        t_eval=TIMES[19::20],
        rtol=1e-12,
        atol=1e-12,
    )
    assert sol.success
    fmu = _cs_run(fmu_path)[19::20]
    assert np.linalg.norm(sol.y.T[-1, :3]) > 0.5  # the run goes somewhere: not a trivial agreement
    assert _rel_err(fmu, sol.y.T) < 1e-6


def test_model_exchange_with_cvode_matches_cosimulation(fmu_path):
    inp = np.array(
        [(0.0, *OMEGA, *WIND), (TIMES[-1], *OMEGA, *WIND)],
        dtype=[("time", float)]
        + [(n, float) for n in ["omega_1", "omega_2", "omega_3", "omega_4", "vw_1", "vw_2", "vw_3"]],
    )
    start = {**{f"v0_{i + 1}": V0[i] for i in range(3)}, **{f"Omega0_{i + 1}": W0[i] for i in range(3)}}
    me = simulate_fmu(
        str(fmu_path),
        fmi_type="ModelExchange",
        solver="CVode",
        relative_tolerance=1e-11,
        stop_time=TIMES[-1],
        output_interval=0.01,
        input=inp,
        start_values=start,
        output=list(RIGID),
    )
    me_y = np.column_stack([me[n] for n in RIGID])
    idx = np.searchsorted(np.round(me["time"], 9), np.round(TIMES, 9))
    cs = _cs_run(fmu_path, dt_internal=5e-4)
    assert _rel_err(me_y[idx], cs) < 1e-6


def test_libcosim_runs_the_fmu_and_agrees_with_fmpy(fmu_path):
    cosim = pytest.importorskip("libcosimpy.CosimExecution")
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    md = read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    ex = cosim.CosimExecution.from_step_size(step_size=int(1e7))  # 10 ms, in nanoseconds
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu_path), instance_name="quadrotor"))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    for name, value in [
        *zip(["omega_1", "omega_2", "omega_3", "omega_4"], OMEGA, strict=True),
        *zip(["vw_1", "vw_2", "vw_3"], WIND, strict=True),
        *zip(["v0_1", "v0_2", "v0_3"], V0, strict=True),
        *zip(["Omega0_1", "Omega0_2", "Omega0_3"], W0, strict=True),
    ]:
        ex.real_initial_value(idx, vr[name], float(value))
    refs = [vr[n] for n in RIGID]
    got = []
    for _ in range(20):
        assert ex.step(10)
        got.append(obs.last_real_values(idx, refs))
    fmpy_y = _cs_run(fmu_path)[9::10]
    got = np.array(got)
    assert np.linalg.norm(got[-1, :3]) > 0.5
    assert np.max(np.abs(got - fmpy_y)) < 1e-9
