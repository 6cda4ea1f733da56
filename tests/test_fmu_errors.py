"""Bad input: a clear FMI error naming the variable, never a crash or a silent NaN state."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from quadnn.plant import PlantError

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize(
    "params, message",
    [
        ({"m": 0.0}, "m = 0 must be > 0"),
        ({"m": -4.0}, "m = -4 must be > 0"),
        ({"r_p": 0.0}, "r_p = 0 must be > 0"),
        ({"J_22": float("nan")}, "J_22 = nan is not finite"),
        ({"dt_internal": -1e-3}, "dt_internal = -0.001 must be > 0"),
        ({"R0_11": 2.0}, "R0_11..R0_33 must form a rotation matrix"),
    ],
)
def test_nonphysical_parameters_are_rejected_by_name(plant, params, message):
    with pytest.raises(PlantError, match=message.replace(".", r"\.")):
        plant.reset(params=params)
    plant.reset()  # the instance is still usable afterwards
    assert np.isfinite(plant.step([880.0] * 4, [0, 0, 0], 0.01)).all()


def test_nan_input_is_rejected_and_the_state_is_kept(plant):
    before = plant.step([880.0] * 4, [1.0, 0, 0], 0.01).copy()
    with pytest.raises(PlantError, match="omega_2 = nan is not finite"):
        plant.step([880.0, np.nan, 880.0, 880.0], [0, 0, 0], 0.01)
    with pytest.raises(PlantError, match="vw_3 = inf is not finite"):
        plant.step([880.0] * 4, [0, 0, np.inf], 0.01)
    only_this = r"^fmi2SetReal returned status 3: fmi2SetReal: omega_1 = -5 is outside \[0, 10000\]$"
    with pytest.raises(PlantError, match=only_this):  # the earlier calls' messages are not repeated
        plant.step([-5.0, 880.0, 880.0, 880.0], [0, 0, 0], 0.01)
    np.testing.assert_array_equal(plant.state()["x"], before[:3])
    assert plant.time == pytest.approx(0.01, abs=1e-15)  # the failed calls advanced neither the FMU nor its clock
    assert np.isfinite(plant.step([880.0] * 4, [0, 0, 0], 0.01)).all()


def test_illegal_call_sequences_return_errors(fmu_path):
    md = read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    messages = []
    from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: messages.append(msg.decode()))
    unzip = extract(str(fmu_path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier="QuadrotorWind")
    fmu.instantiate(callbacks=cb)
    try:
        with pytest.raises(FMICallException):
            fmu.doStep(0.0, 0.01)  # before initialisation
        assert "fmi2DoStep: illegal call sequence in state Instantiated" in messages[-1]
        with pytest.raises(FMICallException):
            fmu.exitInitializationMode()  # without entering it
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        with pytest.raises(FMICallException):
            fmu.setReal([vr["r_p"]], [0.2])  # the geometry is fixed after initialisation
        assert "parameter r_p is fixed after initialisation" in messages[-1]
        fmu.setReal([vr["m"]], [5.0])  # the mass is tunable: a payload (docs/model.md section 9)
        with pytest.raises(FMICallException):
            fmu.setReal([vr["x_1"]], [1.0])  # an output
        with pytest.raises(FMICallException):
            fmu.enterInitializationMode()
        fmu.doStep(0.0, 0.01)  # the right sequence still works
        fmu.terminate()
        with pytest.raises(FMICallException):
            fmu.doStep(0.01, 0.01)  # after terminate
    finally:
        fmu.freeInstance()


def test_wrong_guid_refuses_to_instantiate(fmu_path):
    md = read_model_description(str(fmu_path))
    fmu = FMU2Slave(guid="{not-the-guid}", unzipDirectory=extract(str(fmu_path)), modelIdentifier="QuadrotorWind")
    with pytest.raises(Exception, match="instantiate"):
        fmu.instantiate()
    assert md.guid != "{not-the-guid}"


@pytest.mark.slow
def test_a_thousand_lifecycles_leak_nothing_under_address_sanitizer(tmp_path):
    sys.path.insert(0, str(ROOT / "fmu"))
    import build

    exe = build.build_leak_check()  # gcc with libasan (Debian's gcc ships it)
    env = {**os.environ, "ASAN_OPTIONS": "detect_leaks=1:halt_on_error=1"}
    run = subprocess.run([str(exe), "1000"], capture_output=True, text=True, env=env, timeout=300)
    assert run.returncode == 0, run.stderr[-3000:]
    assert "1000 cycles ok" in run.stdout
    assert "LeakSanitizer" not in run.stderr and "AddressSanitizer" not in run.stderr


def test_freed_plants_leave_fmpy_default_logging_intact(fmu_path):
    # Regression: routing Plant's logger through fmpy's process-wide logger proxy left it pointing
    # at a freed callback, and the next FMU logging with fmpy's default callbacks crashed.
    code = f"""
import gc
from fmpy import extract
from fmpy.fmi2 import FMU2Slave
from quadnn.plant import Plant
for _ in range(3):
    with Plant({str(fmu_path)!r}) as p:
        p.reset(params={{"m": 5.0}})
    del p
    gc.collect()
fmu = FMU2Slave(guid="{{wrong}}", unzipDirectory=extract({str(fmu_path)!r}), modelIdentifier="QuadrotorWind")
try:
    fmu.instantiate()  # logs "GUID does not match" through fmpy's default logger
except Exception:
    print("refused cleanly")
"""
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "refused cleanly" in run.stdout and "GUID does not match" in run.stdout
