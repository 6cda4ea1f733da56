"""The FMU as an artifact: generated files in sync, valid, rebuildable from sources/."""

from __future__ import annotations

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from quadnn.plant import Plant

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "fmu"))
import build  # noqa: E402
import variables  # noqa: E402

# docs/model.md section 5: every physical constant is a parameter.
PHYSICAL = [
    "m",
    "J_11",
    "J_22",
    "J_33",
    "d_h",
    "d_v",
    "r_p",
    "chord",
    "N_b",
    "C_la",
    "theta_0",
    "rho",
    "C_D0",
    "C_alpha",
    "K_beta",
    "C_d",
    "g",
]


def test_generated_files_are_up_to_date():
    assert variables.main(["--check"]) == 0, "run: python fmu/variables.py"


def _fmpy(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "fmpy", *args], capture_output=True, text=True)


def test_fmpy_validate_reports_no_problems(fmu_path):
    assert validate_fmu(str(fmu_path)) == []
    cli = _fmpy("validate", str(fmu_path))
    assert cli.returncode == 0 and "No problems found" in cli.stdout, cli.stdout + cli.stderr


def test_archive_layout(fmu_path):
    names = set(zipfile.ZipFile(fmu_path).namelist())
    assert {
        "modelDescription.xml",
        "binaries/linux64/QuadrotorWind.so",
        "sources/fmi2.c",
        "sources/quadrotor.c",
        "sources/quadrotor.h",
        "sources/lanes.c",
        "sources/model.h",  # the physics, written once (quadrotor.c and lanes.c include it)
        "sources/variables.h",
    } <= names
    md = read_model_description(str(fmu_path))
    assert md.fmiVersion == "2.0"
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.numberOfContinuousStates == 22  # x, v, R, Omega, and the four rotor speeds


def test_variables_have_units_descriptions_and_the_right_causality(fmu_path):
    md = read_model_description(str(fmu_path))
    by_name = {v.name: v for v in md.modelVariables}
    for v in md.modelVariables:
        assert v.description, v.name
        if v.type == "Real":
            assert v.unit, v.name
    tunable = {"m", "J_11", "J_22", "J_33", "C_d"}  # a payload, a changed airframe (docs/model.md section 9)
    for name in PHYSICAL + ["dt_internal"]:
        want = "tunable" if name in tunable else "fixed"
        assert by_name[name].causality == "parameter" and by_name[name].variability == want, name
    for name in ["tau_up", "tau_down", "omega_dot_max", "omega_min", "omega_max"] + [f"eta_{j}" for j in "1234"]:
        assert by_name[name].variability == "tunable", name
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    hubs = [f"dvw_{j}{i}" for j in "1234" for i in "123"]  # the field over the airframe (docs/model.md section 11)
    assert inputs == ["omega_1", "omega_2", "omega_3", "omega_4", "vw_1", "vw_2", "vw_3", *hubs]
    outputs = {v.name for v in md.modelVariables if v.causality == "output"}
    for stem, n in [
        ("x", 3),
        ("v", 3),
        ("Omega", 3),
        ("T", 4),
        ("C_T", 4),
        ("lambda", 4),
        ("alpha", 4),
        ("F", 3),
        ("M", 3),
        ("Delta1", 3),
        ("Delta2", 3),
    ]:
        assert {f"{stem}_{i}" for i in range(1, n + 1)} <= outputs, stem
    assert {f"R_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)} <= outputs


@pytest.mark.slow
def test_fmpy_compile_from_sources_gives_the_same_model(fmu_path, tmp_path):
    # strip the binary so that the result can only come from sources/
    rebuilt = tmp_path / "QuadrotorWind.fmu"
    with zipfile.ZipFile(fmu_path) as src, zipfile.ZipFile(rebuilt, "w") as dst:
        for n in src.namelist():
            if not n.startswith("binaries/"):
                dst.writestr(n, src.read(n))
    cli = _fmpy("compile", "--all-warnings", "--warning-as-error", str(rebuilt))
    assert cli.returncode == 0, cli.stdout[-2000:] + cli.stderr[-2000:]
    assert "binaries/linux64/QuadrotorWind.so" in zipfile.ZipFile(rebuilt).namelist()
    assert validate_fmu(str(rebuilt)) == []
    outs = []
    for path in (fmu_path, rebuilt):
        with Plant(path) as p:
            w = p.get(["omega_hover"])[0]
            for _ in range(100):
                p.step([w * 1.01, w, w * 0.99, w], [3.0, -1.0, 0.5], 0.01)
            outs.append(p.out.copy())
    # cmake's Release flags differ from build.py's -O2: allow round-off, not model differences
    np.testing.assert_allclose(outs[1], outs[0], rtol=1e-9, atol=1e-12)


def test_stale_detection_rebuilds_when_a_source_is_newer(tmp_path):
    target = tmp_path / "Q.fmu"
    assert build.is_stale(target)  # missing
    shutil.copy2(build.ensure_built(), target)
    newest = max(p.stat().st_mtime for p in build.inputs())
    import os

    os.utime(target, (newest + 10, newest + 10))
    assert not build.is_stale(target)
    os.utime(target, (newest - 10, newest - 10))
    assert build.is_stale(target)
