"""The plant as an SSP package (System Structure and Parameterization 1.0) for system-level tools.

    python -m quadnn.ssp --out build/QuadrotorWind.ssp

The archive holds ``SystemStructure.ssd`` (one system with one component, the FMU, every input and
output as a connector, and a parameter binding), ``resources/QuadrotorWind.fmu`` and one parameter
set per vehicle preset, ``resources/vehicle_<preset>.ssv`` (``conf/vehicle/<preset>.yaml`` over the
defaults of :class:`quadnn.params.Vehicle`, with FMI units). The SSD binds the ``paper`` preset;
to fly another, point the binding's ``source`` at its file. libcosim loads it
(``CosimExecution.from_ssp_file``; tests/test_ssp.py).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import zipfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

from omegaconf import OmegaConf

from quadnn import config as qconfig
from quadnn import layout
from quadnn._layout_names import UNITS
from quadnn.conf import CONF_DIR
from quadnn.params import Vehicle
from quadnn.plant import default_fmu_path

NS = (
    'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
    'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
    'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"'
)
DEFAULT_PRESET = "paper"


def vehicle_presets() -> dict[str, dict[str, float]]:
    """Preset name -> FMU parameter values: each ``conf/vehicle/<preset>.yaml`` composed as
    ``vehicle=<preset>`` is (its defaults list included: presets build on ``paper``)."""
    out = {}
    for path in sorted(Path(CONF_DIR, "vehicle").glob("*.yaml")):
        vehicle: Vehicle = OmegaConf.to_object(qconfig.compose_config([f"vehicle={path.stem}"]).vehicle)  # type: ignore[assignment]
        vehicle.validate(f"conf/vehicle/{path.name}")
        out[path.stem] = vehicle.fmu_params()
    return out


def ssv(name: str, params: dict[str, float]) -> str:
    """One parameter set (SSV 1.0) with FMI units."""
    rows = [
        f'    <ssv:Parameter name={quoteattr(k)}><ssv:Real value="{float(v)!r}"'
        + (f' unit="{UNITS[k]}"' if UNITS.get(k) else "")
        + "/></ssv:Parameter>"
        for k, v in params.items()
    ]
    units = sorted({UNITS[k] for k in params if UNITS.get(k)})
    return "\n".join(
        ['<?xml version="1.0" encoding="UTF-8"?>', f'<ssv:ParameterSet {NS} version="1.0" name="{name}">',
         "  <ssv:Parameters>", *rows, "  </ssv:Parameters>", "  <ssv:Units>",
         *[f'    <ssc:Unit name="{u}"><ssc:BaseUnit/></ssc:Unit>' for u in units],
         "  </ssv:Units>", "</ssv:ParameterSet>", ""]
    )  # fmt: skip


def ssd(fmu_name: str, preset: str = DEFAULT_PRESET) -> str:
    """The system structure: the FMU as one component with its inputs and outputs as connectors."""
    conns = [f'        <ssd:Connector name="{n}" kind="input"><ssc:Real/></ssd:Connector>' for n in layout.INPUTS]
    conns += [f'        <ssd:Connector name="{n}" kind="output"><ssc:Real/></ssd:Connector>' for n in layout.OUTPUTS]
    return "\n".join(
        ['<?xml version="1.0" encoding="UTF-8"?>',
         f'<ssd:SystemStructureDescription {NS} version="1.0" name="quadnn">',
         '  <ssd:System name="quadrotor" description="one vehicle: the QuadrotorWind FMU">',
         "    <ssd:Elements>",
         f'      <ssd:Component name="vehicle" type="application/x-fmu-sharedlibrary" source="resources/{fmu_name}">',
         "        <ssd:Connectors>", *conns, "        </ssd:Connectors>",
         "        <ssd:ParameterBindings>",
         f'          <ssd:ParameterBinding source="resources/vehicle_{preset}.ssv"/>',
         "        </ssd:ParameterBindings>",
         "      </ssd:Component>", "    </ssd:Elements>", "  </ssd:System>",
         '  <ssd:DefaultExperiment startTime="0" stopTime="10"/>',
         "</ssd:SystemStructureDescription>", ""]
    )  # fmt: skip


def build_ssp(
    out: Path, fmu: Path | None = None, presets: dict[str, dict[str, float]] | None = None, bind: str = DEFAULT_PRESET
) -> Path:
    """Write the SSP archive to ``out`` (atomically): ``fmu`` (default: the package's, built on
    demand), one SSV per preset (default: :func:`vehicle_presets`), the component bound to ``bind``."""

    fmu = Path(fmu) if fmu is not None else default_fmu_path()
    presets = presets if presets is not None else vehicle_presets()
    if bind not in presets:
        raise ValueError(f"bind = {bind!r}: allowed {sorted(presets)}")
    out.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.NamedTemporaryFile(dir=out.parent, suffix=".tmp", delete=False) as tmp:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("SystemStructure.ssd", ssd(fmu.name, bind))
            z.write(fmu, f"resources/{fmu.name}")
            for name, params in presets.items():
                z.writestr(f"resources/vehicle_{name}.ssv", ssv(name, params))
    shutil.move(tmp.name, out)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("build") / "QuadrotorWind.ssp")
    ap.add_argument("--fmu", type=Path, help="the FMU to pack (default: the package's, built on demand)")
    args = ap.parse_args(argv)
    print(f"wrote {build_ssp(args.out, args.fmu)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
