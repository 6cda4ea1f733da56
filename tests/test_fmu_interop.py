"""The FMU as other tools use it (issue 13): model structure, Model Exchange on SO(3), FMU states,
defaults that hover, variable metadata, and bounded, checked FMI calls.

Expected values: the variable table (fmu/variables.py) and the FMI 2.0 standard (sections 2.1.8
FMU states, 2.2.8 ModelStructure, 4.2.2 fmi2DoStep); tolerances are stated where a number is.
"""

from __future__ import annotations

import ctypes
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model, FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

R_NAMES = [f"R_{i}{j}" for i in "123" for j in "123"]
STATES = [f"x_{i}" for i in "123"] + [f"v_{i}" for i in "123"] + R_NAMES + [f"Omega_{i}" for i in "123"]
STATES += [f"omega_r_{j}" for j in "1234"]  # the rotor speeds (docs/model.md section 9)
INPUTS = {f"omega_{j}" for j in "1234"} | {f"vw_{i}" for i in "123"}


def _xml(fmu_path):
    with zipfile.ZipFile(fmu_path) as zf:
        return ET.fromstring(zf.read("modelDescription.xml"))


def _deps(fmu_path, section: str) -> dict[str, set[str]]:
    """``section`` (Outputs, Derivatives, InitialUnknowns) as unknown name -> names it depends on."""
    root = _xml(fmu_path)
    names = [sv.get("name") for sv in root.find("ModelVariables")]
    out = {}
    for u in root.find("ModelStructure").find(section):
        deps = u.get("dependencies")
        assert deps is not None, "every unknown lists its dependencies"  # absent means "all knowns"
        out[names[int(u.get("index")) - 1]] = {names[int(i) - 1] for i in deps.split()}
    return out


def test_outputs_declare_exact_dependencies(fmu_path):
    out = _deps(fmu_path, "Outputs")
    for s in STATES:  # a state reaches no input without integration
        assert out[s] == {s}
    assert {"omega_1", "omega_r_1"} <= out["T_1"] and not {"omega_2", "omega_r_2"} & out["T_1"]  # its own speed
    der = _deps(fmu_path, "Derivatives")
    assert der["der(omega_r_3)"] == {"omega_r_3", "omega_3"}  # eq. motor: its own state and command
    assert {"vw_1", "v_1", "R_11", "Omega_3"} <= out["F_1"] and "x_1" not in out["F_1"]  # no ground effect
    der = _deps(fmu_path, "Derivatives")
    assert der["der(x_2)"] == {"v_2"}  # eq. EC1
    assert der["der(R_12)"] == set(R_NAMES) | {f"Omega_{i}" for i in "123"}  # EC3 + its stabilising term
    init = _deps(fmu_path, "InitialUnknowns")
    assert init["v_1"] == {"v0_1"} and "vw_1" not in init["x_1"]


def _direct_feedthrough_loop(deps: dict[str, set[str]], connections: list[tuple[str, str]]) -> bool:
    """Is there a cycle output -> input -> output through direct feedthrough, in a system of
    instances ``a`` and ``b`` connected by ``(from_output, to_input)`` (names ``inst.var``)?"""
    edges: dict[str, set[str]] = {}
    for inst in ("a", "b"):
        for o, ds in deps.items():
            for d in ds:
                if d in INPUTS:  # only inputs feed through; states are knowns
                    edges.setdefault(f"{inst}.{d}", set()).add(f"{inst}.{o}")  # input -> output it feeds
    for src, dst in connections:
        edges.setdefault(src, set()).add(dst)
    seen, stack = set(), set()

    def visit(n: str) -> bool:
        if n in stack:
            return True
        if n in seen:
            return False
        seen.add(n)
        stack.add(n)
        loop = any(visit(m) for m in edges.get(n, ()))
        stack.discard(n)
        return loop

    return any(visit(n) for n in list(edges))


def test_two_vehicles_coupled_through_v_to_wind_make_no_algebraic_loop(fmu_path):
    # the check an importer like OMSimulator makes from ModelStructure: v -> vw both ways is a loop
    # only if v depended directly on vw; with the declared dependencies it does not
    deps = _deps(fmu_path, "Outputs")
    coupled = [(f"a.v_{i}", f"b.vw_{i}") for i in "123"] + [(f"b.v_{i}", f"a.vw_{i}") for i in "123"]
    assert not _direct_feedthrough_loop(deps, coupled)
    assert _direct_feedthrough_loop(deps, [("a.F_1", "b.vw_1"), ("b.F_1", "a.vw_1")])  # the check has teeth


def test_two_vehicles_coupled_in_libcosim(fmu_path):
    # libcosim (libcosimpy, from PyPI) co-simulates two instances with v -> vw both ways; vehicle a
    # starts moving at 1 m/s along e1, so b feels a 1 m/s wind and a feels b's velocity
    cosim = pytest.importorskip("libcosimpy.CosimExecution")
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    vr = {v.name: v.valueReference for v in read_model_description(str(fmu_path)).modelVariables}
    ex = cosim.CosimExecution.from_step_size(step_size=int(2e6))  # ns: 2 ms
    a, b = (ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu_path), instance_name=n)) for n in ("a", "b"))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    ex.real_initial_value(a, vr["v0_1"], 1.0)
    for i in "123":  # (libcosimpy 0.0.6 returns the C status here: 0 is success)
        assert ex.connect_real_variables(a, vr[f"v_{i}"], b, vr[f"vw_{i}"]) in (0, True)
        assert ex.connect_real_variables(b, vr[f"v_{i}"], a, vr[f"vw_{i}"]) in (0, True)
    assert ex.simulate_until(target_time=int(1e9))  # 1 s: no algebraic-loop error, every step OK
    wind_b = obs.last_real_values(b, [vr["vw_1"]])[0]
    va = obs.last_real_values(a, [vr["v_1"]])[0]
    assert wind_b == pytest.approx(va, abs=0.05) and 0.5 < va < 1.0  # a slows in b's wake-free drag


def test_model_exchange_keeps_R_on_SO3_at_default_tolerances(fmu_path):
    # fmpy's CVode at the FMU's default tolerance (DefaultExperiment, 1e-10), tumbling at hover
    # thrust for 20 s: ||R^T R - I|| <= 1e-9 at every output point (measured 4e-10; without the
    # stabilising term 1.4e-7 at this tolerance, and 2.4e-3 at fmpy's own default 1e-5)
    r = simulate_fmu(str(fmu_path), fmi_type="ModelExchange", solver="CVode", stop_time=20.0, output_interval=0.1,
                     start_values={"Omega0_1": 1.0, "Omega0_2": 2.0, "Omega0_3": 3.0}, output=R_NAMES)  # fmt: skip
    R = np.stack([r[n] for n in R_NAMES], -1).reshape(-1, 3, 3)
    err = np.linalg.norm(np.einsum("kji,kjl->kil", R, R) - np.eye(3), axis=(1, 2))
    assert err.max() <= 1e-9, err.max()
    assert np.abs(R[-1] - R[0]).max() > 0.5  # it did tumble


def test_model_exchange_at_a_loose_tolerance_stays_bounded(fmu_path):
    # at 1e-5 the solver's interpolated outputs leave SO(3) by ~1e-6, but the error no longer grows
    r = simulate_fmu(str(fmu_path), fmi_type="ModelExchange", solver="CVode", stop_time=20.0, output_interval=0.5,
                     relative_tolerance=1e-5, start_values={"Omega0_1": 1.0, "Omega0_2": 2.0, "Omega0_3": 3.0},
                     output=R_NAMES)  # fmt: skip
    R = np.stack([r[n] for n in R_NAMES], -1).reshape(-1, 3, 3)
    err = np.linalg.norm(np.einsum("kji,kjl->kil", R, R) - np.eye(3), axis=(1, 2))
    assert err.max() < 1e-4 and err[-10:].max() < 1e-5  # measured 8.7e-6 and 5.8e-7


def _slave(fmu_path, messages: list[str] | None = None):
    md = read_model_description(str(fmu_path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu_path)), modelIdentifier="QuadrotorWind")
    cb = fmi2CallbackFunctions()
    sink = messages if messages is not None else []
    cb.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: sink.append(msg.decode()))
    fmu._keep = cb  # the callback must outlive the instance
    fmu.instantiate(callbacks=cb)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return fmu, vr


def _run(fmu, vr, t0: float, seconds: float, h: float = 0.01) -> np.ndarray:
    """Step ``seconds`` in tumbling flight with a varying wind; the states after each step."""
    rows, t = [], t0
    for _ in range(int(round(seconds / h))):
        fmu.setReal([vr[f"omega_{j}"] for j in "1234"], [880.0, 900.0, 870.0, 890.0])
        fmu.setReal([vr["vw_1"], vr["vw_2"]], [5.0 + np.sin(t), 2.0 * np.cos(3 * t)])
        fmu.doStep(t, h)
        t += h
        rows.append(fmu.getReal([vr[s] for s in STATES]))
    return np.array(rows)


def _started(fmu_path):
    fmu, vr = _slave(fmu_path)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([vr["Omega0_1"], vr["Omega0_3"]], [0.5, -0.3])
    fmu.exitInitializationMode()
    return fmu, vr


def test_fmu_state_save_and_restore_is_bit_identical(fmu_path):
    fmu, vr = _started(fmu_path)
    try:
        _run(fmu, vr, 0.0, 1.0)
        saved = fmu.getFMUState()
        first = _run(fmu, vr, 1.0, 1.0)
        fmu.setFMUState(saved)
        again = _run(fmu, vr, 1.0, 1.0)
        np.testing.assert_array_equal(again, first)  # bit for bit
        fmu.freeFMUState(saved)
    finally:
        fmu.terminate()
        fmu.freeInstance()


def test_a_serialised_state_restored_into_a_fresh_instance_is_bit_identical(fmu_path):
    a, vr = _started(fmu_path)
    b, _ = _started(fmu_path)
    try:
        _run(a, vr, 0.0, 1.0)
        blob = a.serializeFMUState(a.getFMUState())
        first = _run(a, vr, 1.0, 1.0)
        b.setFMUState(b.deserializeFMUState(bytes(blob)))
        np.testing.assert_array_equal(_run(b, vr, 1.0, 1.0), first)
        with pytest.raises(FMICallException):  # a foreign blob is refused with a message
            b.deserializeFMUState(bytes(len(blob)))
    finally:
        for f in (a, b):
            f.terminate()
            f.freeInstance()


def test_the_default_experiment_hovers(fmu_path):
    # the inputs start at omega_hover of the default vehicle: a plain simulation stays put
    md = read_model_description(str(fmu_path))
    start = {v.name: v.start for v in md.modelVariables}
    fmu, vr = _started(fmu_path)
    hover = fmu.getReal([vr["omega_hover"]])[0]
    fmu.terminate()
    fmu.freeInstance()
    assert float(start["omega_1"]) == pytest.approx(hover, rel=1e-14)  # same closed form in Python and C
    r = simulate_fmu(str(fmu_path), output=["x_1", "x_3"])  # defaults only: 10 s, Co-Simulation
    assert r["time"][-1] == pytest.approx(10.0)
    assert np.abs(r["x_3"]).max() < 1e-9 and np.abs(r["x_1"]).max() < 1e-9  # measured 8e-13 m


def test_variables_carry_min_max_nominal_and_units_that_compose(fmu_path):
    md = read_model_description(str(fmu_path))
    v = {x.name: x for x in md.modelVariables}
    assert (float(v["omega_1"].min), float(v["omega_1"].nominal)) == (0.0, 1000.0)
    assert float(v["m"].min) == 0.0 and float(v["C_d"].min) == 0.0 and float(v["N_b"].max) == 12.0
    units = {u.name: u.baseUnit for u in md.unitDefinitions}
    ct = units[v["C_T_prime"].unit]  # T = C'_T omega^2 in N with omega in rad/s: N s^2 / rad^2
    assert (ct.kg, ct.m, ct.s, ct.rad) == (1, 1, 0, -2)
    w = units[v["omega_1"].unit]
    assert (w.s, w.rad) == (-1, 1)
    from quadnn.params import Vehicle
    from quadnn.ranges import Range

    # the vehicle's config ranges lie inside the FMU's: a config that validates always loads
    for f in Vehicle.__dataclass_fields__.values():
        rng: Range = f.metadata["range"]
        if f.name in v and v[f.name].min is not None and (rng.ge is not None or rng.gt is not None):
            assert (rng.ge if rng.ge is not None else rng.gt) >= float(v[f.name].min), f.name


@pytest.mark.parametrize(
    "name, value, words",
    [("C_d", -0.1, "C_d = -0.1 is outside [0, inf]"), ("C_alpha", -1.0, "C_alpha = -1 is outside [0, inf]"),
     ("K_beta", -0.25, "K_beta = -0.25 is outside"), ("C_D0", -0.01, "C_D0 = -0.01 is outside"),
     ("N_b", 13.0, "N_b = 13 is outside [1, 12]"), ("d_v", 2.0, "d_v = 2 is outside [-1, 1]"),
     ("omega_1", 1e200, "omega_1 = 1e+200 is outside [0, 10000]"), ("vw_2", -1e3, "vw_2 = -1000 is outside")],
)  # fmt: skip
def test_every_coefficient_and_input_is_range_checked(fmu_path, name, value, words):
    messages: list[str] = []
    fmu, vr = _slave(fmu_path, messages)
    try:
        with pytest.raises(FMICallException):
            fmu.setReal([vr[name]], [value])
        assert words in messages[-1]
    finally:
        fmu.freeInstance()


@pytest.mark.parametrize(
    "setup, t, h, words",
    [
        ({}, 0.0, 1e16, "more than max_substeps = 1e+06"),  # was: OK after one giant step
        ({}, 0.0, 1e4, "needs 1e+07 internal steps"),  # was: seconds of work
        ({"dt_internal": 1e-9}, 0.0, 0.01, "needs 1e+07 internal steps"),  # was: hours
        ({}, float("nan"), 0.01, "communication point nan is not the FMU's time 0"),
        ({}, 0.5, 0.01, "communication point 0.5 is not the FMU's time 0"),
    ],
)
def test_do_step_checks_its_time_and_bounds_its_work(fmu_path, setup, t, h, words):
    import time

    messages: list[str] = []
    fmu, vr = _slave(fmu_path, messages)
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        for k, val in setup.items():
            fmu.setReal([vr[k]], [val])
        fmu.exitInitializationMode()
        t0 = time.perf_counter()
        with pytest.raises(FMICallException):
            fmu.doStep(t, h)
        assert time.perf_counter() - t0 < 0.1  # refused before any work
        assert words in messages[-1], messages[-1]
        fmu.doStep(0.0, 1e-4)  # the instance is still usable
    finally:
        fmu.freeInstance()


def test_non_finite_derivatives_are_errors_in_model_exchange(fmu_path):
    md = read_model_description(str(fmu_path))
    messages: list[str] = []
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: messages.append(msg.decode()))
    fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(str(fmu_path)), modelIdentifier="QuadrotorWind")
    fmu.instantiate(callbacks=cb)
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.enterContinuousTimeMode()
        n = md.numberOfContinuousStates
        x = np.zeros(n)
        x[6:15] = np.eye(3).ravel()
        x[15:18] = 1e200  # finite, but Omega x J Omega overflows
        fmu.setContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), n)
        dx = np.zeros(n)
        with pytest.raises(FMICallException):
            fmu.getDerivatives(dx.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), n)
        assert "fmi2GetDerivatives: der(v_1) is not finite" in messages[-1] or "is not finite" in messages[-1]
        vr = {v.name: v.valueReference for v in md.modelVariables}
        with pytest.raises(FMICallException):  # and the outputs computed from them
            fmu.getReal([vr["M_1"]])
    finally:
        fmu.freeInstance()


NULL_CALLS = """
import ctypes, sys
from fmpy import extract, read_model_description
lib = ctypes.CDLL(sys.argv[1])
md = read_model_description(sys.argv[2])

LOGGER = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)
class CB(ctypes.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", ctypes.c_void_p), ("freeMemory", ctypes.c_void_p),
                ("stepFinished", ctypes.c_void_p), ("componentEnvironment", ctypes.c_void_p)]
log = LOGGER(lambda *a: None)
cb = CB(log, None, None, None, None)
lib.fmi2Instantiate.restype = ctypes.c_void_p
lib.fmi2Instantiate.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_void_p,
                                ctypes.c_int, ctypes.c_int]
for kind in (0, 1):  # Model Exchange, then Co-Simulation
    c = ctypes.c_void_p(lib.fmi2Instantiate(b"n", kind, md.guid.encode(), b"", ctypes.byref(cb), 0, 0))
    lib.fmi2SetupExperiment(c, 0, ctypes.c_double(0), ctypes.c_double(0), 0, ctypes.c_double(0))
    lib.fmi2EnterInitializationMode(c)
    lib.fmi2ExitInitializationMode(c)
    N = None
    calls = [
        ("fmi2GetRealStatus", (c, 2, N)), ("fmi2GetStatus", (c, 0, N)), ("fmi2GetReal", (c, N, 1, N)),
        ("fmi2SetReal", (c, N, 1, N)), ("fmi2GetInteger", (c, N, 1, N)), ("fmi2GetBoolean", (c, N, 1, N)),
        ("fmi2SetBoolean", (c, N, 1, N)), ("fmi2GetFMUstate", (c, N)), ("fmi2SetFMUstate", (c, N)),
        ("fmi2FreeFMUstate", (c, N)), ("fmi2SerializedFMUstateSize", (c, N, N)),
        ("fmi2SerializeFMUstate", (c, N, N, 0)), ("fmi2DeSerializeFMUstate", (c, N, 0, N)),
        ("fmi2NewDiscreteStates", (c, N)), ("fmi2CompletedIntegratorStep", (c, 0, N, N)),
        ("fmi2SetContinuousStates", (c, N, 22)), ("fmi2GetDerivatives", (c, N, 22)),
        ("fmi2GetContinuousStates", (c, N, 22)), ("fmi2GetNominalsOfContinuousStates", (c, N, 22)),
        ("fmi2SetDebugLogging", (c, 1, 2, N)), ("fmi2DoStep", (N, ctypes.c_double(0), ctypes.c_double(0.01), 0)),
        ("fmi2GetReal", (N, N, 0, N)), ("fmi2Terminate", (N,)), ("fmi2Reset", (N,)),
    ]
    for name, args in calls:
        status = getattr(lib, name)(*args)
        assert status in (3, 4) or (name in ("fmi2NewDiscreteStates",) and kind == 1), (name, status)
    if kind == 1:
        assert lib.fmi2EnterEventMode(c) == 3
    lib.fmi2FreeInstance(c)
lib.fmi2FreeInstance(None)
print("no crash")
"""


def test_null_pointers_are_errors_not_crashes(fmu_binary, fmu_path, tmp_path):
    script = tmp_path / "null_calls.py"
    script.write_text(textwrap.dedent(NULL_CALLS))
    r = subprocess.run([sys.executable, str(script), str(fmu_binary), str(fmu_path)], capture_output=True, text=True)
    assert r.returncode == 0 and "no crash" in r.stdout, (r.returncode, r.stderr[-2000:])


def test_a_trimmed_vehicle_forks_into_a_batch_bit_for_bit(fmu_path):
    # quadnn's use of FMU states: trim once (2 s in steady wind), fork into a batch, fly on. Each
    # forked vehicle fed the same inputs as the original continues exactly as the original does.
    from quadnn.plant import BatchPlant, Plant

    omega, wind = [880.0, 900.0, 870.0, 890.0], [6.0, 1.0, 0.0]
    with Plant(fmu_path) as p, BatchPlant(3, fmu_path) as batch:
        p.reset(Omega0=[0.2, 0.0, -0.1])
        for _ in range(200):
            p.step(omega, wind, 0.01)
        snap = p.snapshot()
        batch.reset()
        out = batch.fork(snap).copy()
        np.testing.assert_array_equal(out[1], p.out)  # the fork starts where the original is
        assert batch.time == p.time == pytest.approx(2.0)
        for _ in range(100):
            ref = p.step(omega, wind, 0.01).copy()
            got = batch.step(np.array([omega] * 3), np.array([wind, [0.0, 0.0, 0.0], wind]), 0.01)
        np.testing.assert_array_equal(got[0], ref)
        np.testing.assert_array_equal(got[2], ref)
        assert np.abs(got[1] - ref).max() > 1e-3  # the middle one flew in still air: forks are independent
        p.restore(snap)  # and a checkpoint rolls the original back
        np.testing.assert_array_equal(p.out, out[0])
