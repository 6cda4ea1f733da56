"""The SSP package (quadnn/ssp.py) loads and runs in libcosim, and its parameter sets take effect."""

from __future__ import annotations

import xml.etree.ElementTree as ET
import zipfile

import pytest

from quadnn.params import Vehicle
from quadnn.ssp import build_ssp, vehicle_presets

SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"


@pytest.mark.slow
def test_one_parameter_set_per_vehicle_preset_with_units(tmp_path, fmu_path):
    path = build_ssp(tmp_path / "q.ssp", fmu_path)
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        assert {"SystemStructure.ssd", f"resources/{fmu_path.name}"} <= names
        for preset in vehicle_presets():
            root = ET.fromstring(z.read(f"resources/vehicle_{preset}.ssv"))
            values = {p.get("name"): p.find(f"{SSV}Real") for p in root.iter(f"{SSV}Parameter")}
            assert float(values["m"].get("value")) == Vehicle().m if preset == "paper" else True
            assert values["m"].get("unit") == "kg" and values["J_11"].get("unit") == "kg.m2"
            assert set(values) == set(Vehicle().fmu_params())


def _fly(ssp, seconds: float = 1.0) -> float:
    """x_3 (m, down) after ``seconds`` in libcosim, from the SSP alone."""
    cosim = pytest.importorskip("libcosimpy.CosimExecution")
    from libcosimpy.CosimObserver import CosimObserver

    ex = cosim.CosimExecution.from_ssp_file(str(ssp), step_size=int(2e6))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    assert ex.num_slaves() == 1
    assert ex.simulate_until(target_time=int(seconds * 1e9))
    ref = {v.name.decode(): v.reference for v in ex.slave_variables(0)}
    return obs.last_real_values(0, [ref["x_3"]])[0]


@pytest.mark.slow
def test_libcosim_flies_the_ssp_and_applies_its_parameter_set(tmp_path, fmu_path):
    # the inputs start at hover for the paper vehicle: bound to it, the vehicle hovers; bound to a
    # set with 20 % more mass it sinks (less than g/6 t^2/2 = 0.82 m: descent raises the thrust),
    # exactly as fmpy flies the FMU with that mass (same binary, same steps: to round-off)
    from fmpy import simulate_fmu

    assert abs(_fly(build_ssp(tmp_path / "paper.ssp", fmu_path))) < 1e-6
    heavy = {"heavy": {**Vehicle().fmu_params(), "m": 1.2 * Vehicle().m}, **vehicle_presets()}
    sink = _fly(build_ssp(tmp_path / "heavy.ssp", fmu_path, presets=heavy, bind="heavy"))
    ref = simulate_fmu(str(fmu_path), stop_time=1.0, output_interval=0.002, start_values={"m": 1.2 * Vehicle().m},
                       output=["x_3"])  # fmt: skip
    assert 0.5 < sink < 0.82
    assert sink == pytest.approx(ref["x_3"][-1], abs=1e-9)


@pytest.mark.slow
def test_binding_an_unknown_preset_fails_naming_the_presets(tmp_path, fmu_path):
    with pytest.raises(
        ValueError,
        match=r"bind = 'nope': allowed \['iris_motors', 'neural_fly', 'paper', 'paper_motors', 'stiff_rotor'\]",
    ):
        build_ssp(tmp_path / "x.ssp", fmu_path, bind="nope")
