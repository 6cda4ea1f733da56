"""The FMU's variables: one table, the single source of truth.

``python fmu/variables.py`` writes ``fmu/modelDescription.xml`` and ``fmu/src/variables.h``
from it; both are committed so that the FMU's ``sources/`` rebuild without Python, and a test
checks that they are up to date. Value references are the row order within each type.

Every parameter carries a unit and its source (shared/DESIGN.md section 5).
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

HERE = Path(__file__).resolve().parent
MODEL_IDENTIFIER = "QuadrotorWind"
GUID = "{8c4e2a61-7d0b-4f55-9a3e-2b1f0c9d6e71}"
SOURCE_FILES = ("fmi2.c", "quadrotor.c")


@dataclass(frozen=True)
class Var:
    """One FMI scalar variable."""

    name: str
    kind: str  # param | input | state | output | derivative | calculated
    unit: str
    description: str
    start: float | None = None
    positive: bool = False  # a parameter that must be > 0
    derivative_of: str | None = None


def _vec(prefix: str, kind: str, unit: str, what: str, n: int = 3, start=None) -> list[Var]:
    starts = start if start is not None else [None] * n
    return [Var(f"{prefix}_{i + 1}", kind, unit, f"{what}, component {i + 1}", starts[i]) for i in range(n)]


_R_NAMES = [f"R_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
_EYE = [1.0 if i == j else 0.0 for i in range(3) for j in range(3)]

PARAMETERS: list[Var] = [
    Var("m", "param", "kg", "vehicle mass [Lee, Leok & McClamroch 2010]", 4.34, True),
    Var("J_11", "param", "kg.m2", "inertia about b1 [Lee 2010]", 0.0820, True),
    Var("J_22", "param", "kg.m2", "inertia about b2 [Lee 2010]", 0.0845, True),
    Var("J_33", "param", "kg.m2", "inertia about b3 [Lee 2010]", 0.1377, True),
    Var("d_h", "param", "m", "horizontal rotor offset from the centre of mass [Lee 2010]", 0.315, True),
    Var("d_v", "param", "m", "b3 coordinate of the rotor discs, < 0 above the CoM [Pounds X-4]", -0.007),
    Var("r_p", "param", "m", "rotor radius [Pounds X-4]", 0.165, True),
    Var("chord", "param", "m", "blade chord c [Pounds X-4]", 0.018, True),
    Var("N_b", "param", "1", "number of blades per rotor [Pounds X-4]", 2.0, True),
    Var("C_la", "param", "1/rad", "blade lift-curve slope C_l_alpha [Pounds X-4]", 5.5, True),
    Var("theta_0", "param", "rad", "blade pitch at 75 % radius [Pounds X-4]", 0.153, True),
    Var("rho", "param", "kg/m3", "air density [Pounds]", 1.184, True),
    Var("C_D0", "param", "1", "blade profile drag coefficient [typical]", 0.008),
    Var("C_alpha", "param", "rad.s/m", "flapping-angle coefficient [order of magnitude]", 0.002),
    Var("K_beta", "param", "N.m/rad", "hub stiffness of the blade [order of magnitude]", 0.25),
    Var("C_d", "param", "kg/m", "body drag coefficient, N/(m/s)^2 [order of magnitude]", 0.1),
    Var("g", "param", "m/s2", "gravitational acceleration", 9.81, True),
    Var("dt_internal", "param", "s", "largest internal step of the Co-Simulation integrator", 1e-3, True),
    *_vec("x0", "param", "m", "initial position (inertial)", start=[0.0] * 3),
    *_vec("v0", "param", "m/s", "initial velocity (inertial)", start=[0.0] * 3),
    *[
        Var(f"R0_{n[2:]}", "param", "1", f"initial attitude, entry {n[2:]} (body to inertial)", s)
        for n, s in zip(_R_NAMES, _EYE, strict=True)
    ],
    *_vec("Omega0", "param", "rad/s", "initial body angular velocity", start=[0.0] * 3),
]

INPUTS: list[Var] = [
    *[Var(f"omega_{j}", "input", "rad/s", f"speed of rotor {j} (>= 0)", 0.0) for j in (1, 2, 3, 4)],
    *_vec("vw", "input", "m/s", "wind velocity (inertial)", start=[0.0] * 3),
]

STATES: list[Var] = [
    *_vec("x", "state", "m", "position of the centre of mass (inertial)"),
    *_vec("v", "state", "m/s", "velocity (inertial)"),
    *[Var(n, "state", "1", f"attitude, entry {n[2:]} (body to inertial)") for n in _R_NAMES],
    *_vec("Omega", "state", "rad/s", "body angular velocity"),
]

_STATE_UNIT_DT = {"m": "m/s", "m/s": "m/s2", "1": "1/s", "rad/s": "rad/s2"}
DERIVATIVES: list[Var] = [
    Var(
        f"der({s.name})",
        "derivative",
        _STATE_UNIT_DT[s.unit],
        f"time derivative of {s.name}",
        derivative_of=s.name,
    )
    for s in STATES
]

OUTPUTS: list[Var] = [
    *[Var(f"T_{j}", "output", "N", f"thrust of rotor {j}") for j in (1, 2, 3, 4)],
    *[Var(f"Q_{j}", "output", "N.m", f"reaction torque of rotor {j}") for j in (1, 2, 3, 4)],
    *[Var(f"C_T_{j}", "output", "1", f"thrust coefficient of rotor {j}") for j in (1, 2, 3, 4)],
    *[Var(f"lambda_{j}", "output", "1", f"induced inflow ratio of rotor {j}") for j in (1, 2, 3, 4)],
    *[Var(f"alpha_{j}", "output", "rad", f"blade flapping angle of rotor {j}") for j in (1, 2, 3, 4)],
    *_vec("F", "output", "N", "total external force U_e (inertial)"),
    *_vec("M", "output", "N.m", "total external moment M_e (body)"),
    *_vec("Delta1", "output", "N", "true disturbance U'_e - U_e (inertial)"),
    *_vec("Delta2", "output", "N.m", "true disturbance M'_e - M_e (body)"),
    Var("inflow_residual", "output", "1", "largest scaled residual of the inflow solve"),
]

CALCULATED: list[Var] = [
    Var("C_T_prime", "calculated", "N.s2", "controller thrust constant C'_T from the hover closed form"),
    Var("C_TQ", "calculated", "m", "controller torque-to-thrust ratio from the hover closed form"),
    Var("omega_hover", "calculated", "rad/s", "rotor speed for hover in still air, m g = 4 C'_T w^2"),
]

REALS: list[Var] = PARAMETERS + INPUTS + STATES + DERIVATIVES + OUTPUTS + CALCULATED
INTEGERS: list[Var] = [
    Var("inflow_failures", "output", "", "inflow solves that hit the iteration cap so far"),
]
BOOLEANS: list[Var] = [
    Var("aero", "param", "", "blade-element wind model on; off: the plant equals the controller model", 1.0),
]

# unit -> exponents of (kg, m, s, rad)
UNITS = {
    "1": (0, 0, 0, 0),
    "kg": (1, 0, 0, 0),
    "kg.m2": (1, 2, 0, 0),
    "m": (0, 1, 0, 0),
    "s": (0, 0, 1, 0),
    "1/s": (0, 0, -1, 0),
    "m/s": (0, 1, -1, 0),
    "m/s2": (0, 1, -2, 0),
    "rad": (0, 0, 0, 1),
    "1/rad": (0, 0, 0, -1),
    "rad/s": (0, 0, -1, 1),
    "rad/s2": (0, 0, -2, 1),
    "rad.s/m": (0, -1, 1, 1),
    "N": (1, 1, -2, 0),
    "N.m": (1, 2, -2, 0),
    "N.m/rad": (1, 2, -2, -1),
    "N.s2": (1, 1, 0, 0),
    "kg/m": (1, -1, 0, 0),
    "kg/m3": (1, -3, 0, 0),
}


def _c_ident(name: str) -> str:
    return name.replace("der(", "der_").replace(")", "")


def model_description() -> str:
    """The modelDescription.xml text (FMI 2.0, Model Exchange and Co-Simulation)."""
    vr = {v.name: i for i, v in enumerate(REALS)}
    src = "".join(f'\n      <File name="{f}"/>' for f in SOURCE_FILES)
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        "<fmiModelDescription",
        '  fmiVersion="2.0"',
        f'  modelName="{MODEL_IDENTIFIER}"',
        f'  guid="{GUID}"',
        '  description="Quadrotor on SE(3) with a blade-element wind model (Bisheban and Lee)"',
        '  generationTool="quadnn fmu/variables.py"',
        '  variableNamingConvention="flat"',
        '  numberOfEventIndicators="0">',
        f'  <ModelExchange modelIdentifier="{MODEL_IDENTIFIER}" canNotUseMemoryManagementFunctions="true">',
        f"    <SourceFiles>{src}\n    </SourceFiles>",
        "  </ModelExchange>",
        f'  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true"'
        ' canNotUseMemoryManagementFunctions="true">',
        f"    <SourceFiles>{src}\n    </SourceFiles>",
        "  </CoSimulation>",
        "  <UnitDefinitions>",
    ]
    for name, (kg, m, s, rad) in UNITS.items():
        attrs = "".join(f' {k}="{e}"' for k, e in (("kg", kg), ("m", m), ("s", s), ("rad", rad)) if e)
        out.append(f'    <Unit name="{name}"><BaseUnit{attrs}/></Unit>')
    out += [
        "  </UnitDefinitions>",
        "  <LogCategories>",
        '    <Category name="logStatusError" description="errors"/>',
        '    <Category name="logStatusWarning" description="warnings"/>',
        '    <Category name="logCalls" description="every FMI call"/>',
        "  </LogCategories>",
        '  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.002"/>',
        "  <ModelVariables>",
    ]
    index = {}

    def emit(v: Var, vref: int, typ: str) -> None:
        index[v.name] = len(index) + 1
        if v.kind == "param":
            attrs = 'causality="parameter" variability="fixed" initial="exact"'
        elif v.kind == "input":
            attrs = 'causality="input" variability="continuous"'
        elif v.kind == "calculated":
            attrs = 'causality="calculatedParameter" variability="fixed" initial="calculated"'
        elif v.kind == "derivative":
            attrs = 'causality="local" variability="continuous" initial="calculated"'
        elif typ == "Integer":
            attrs = 'causality="output" variability="discrete" initial="calculated"'
        else:
            attrs = 'causality="output" variability="continuous" initial="calculated"'
        inner = ""
        if typ == "Real":
            extra = f' unit="{v.unit}"' if v.unit else ""
            if v.derivative_of:
                extra += f' derivative="{index[v.derivative_of]}"'
            if v.start is not None:
                extra += f' start="{v.start!r}"'
            inner = f"<Real{extra}/>"
        elif typ == "Boolean":
            inner = f'<Boolean start="{"true" if v.start else "false"}"/>'
        else:
            inner = "<Integer/>"
        out.append(
            f'    <!-- {index[v.name]} --><ScalarVariable name={quoteattr(v.name)} valueReference="{vref}"'
            f" description={quoteattr(v.description)} {attrs}>{inner}</ScalarVariable>"
        )

    for v in REALS:
        emit(v, vr[v.name], "Real")
    for i, v in enumerate(INTEGERS):
        emit(v, i, "Integer")
    for i, v in enumerate(BOOLEANS):
        emit(v, i, "Boolean")
    out += ["  </ModelVariables>", "  <ModelStructure>", "    <Outputs>"]
    outputs = [v for v in STATES + OUTPUTS + INTEGERS]
    out += [f'      <Unknown index="{index[v.name]}"/>' for v in outputs]
    out += ["    </Outputs>", "    <Derivatives>"]
    out += [f'      <Unknown index="{index[v.name]}"/>' for v in DERIVATIVES]
    out += ["    </Derivatives>", "    <InitialUnknowns>"]
    initial = sorted(index[v.name] for v in outputs + DERIVATIVES + CALCULATED)
    out += [f'      <Unknown index="{i}"/>' for i in initial]
    out += ["    </InitialUnknowns>", "  </ModelStructure>", "</fmiModelDescription>", ""]
    return "\n".join(out)


def c_header() -> str:
    """The C header with value references, start values, names and checks."""
    kinds = {"param": 0, "input": 1, "state": 2, "derivative": 3, "output": 4, "calculated": 5}
    lines = [
        "/* Generated by fmu/variables.py -- do not edit. */",
        "#ifndef QW_VARIABLES_H",
        "#define QW_VARIABLES_H",
        "",
        "enum {",
    ]
    lines += [f"    VR_{_c_ident(v.name)} = {i}," for i, v in enumerate(REALS)]
    lines += [f"    QW_N_REAL = {len(REALS)}", "};", ""]
    lines += [f"#define VRI_{v.name} {i}" for i, v in enumerate(INTEGERS)]
    lines += [f"#define QW_N_INTEGER {len(INTEGERS)}"]
    lines += [f"#define VRB_{v.name} {i}" for i, v in enumerate(BOOLEANS)]
    lines += [f"#define QW_N_BOOLEAN {len(BOOLEANS)}", ""]
    lines.append(f'#define QW_GUID "{GUID}"')
    lines.append("enum { QW_PARAM = 0, QW_INPUT, QW_STATE, QW_DERIVATIVE, QW_OUTPUT, QW_CALCULATED };")
    lines.append("static const double qw_real_start[QW_N_REAL] = {")
    lines += [f"    {v.start if v.start is not None else 0.0!r}, /* {v.name} */" for v in REALS]
    lines += ["};", "static const char *const qw_real_name[QW_N_REAL] = {"]
    lines += [f'    "{v.name}",' for v in REALS]
    lines += ["};", "static const unsigned char qw_real_kind[QW_N_REAL] = {"]
    lines += [f"    {kinds[v.kind]}, /* {v.name} */" for v in REALS]
    lines += ["};", "static const unsigned char qw_real_positive[QW_N_REAL] = {"]
    lines += ["    " + ", ".join("1" if v.positive else "0" for v in REALS)]
    lines += ["};", "static const char *const qw_integer_name[QW_N_INTEGER] = {"]
    lines += [f'    "{v.name}",' for v in INTEGERS]
    lines += ["};", "static const char *const qw_boolean_name[QW_N_BOOLEAN] = {"]
    lines += [f'    "{v.name}",' for v in BOOLEANS]
    lines += [
        "};",
        "static const int qw_boolean_start[QW_N_BOOLEAN] = {" + ", ".join(str(int(v.start)) for v in BOOLEANS) + "};",
    ]
    lines += ["", "#endif", ""]
    return "\n".join(lines)


def py_names() -> str:
    """``quadnn/_layout_names.py``: the plant's variable names, order and units for Python
    (``quadnn/layout.py`` turns them into slices and accessors)."""

    def names(vs: list[Var]) -> str:
        return "(\n" + "".join(f"    {json.dumps(v.name)},\n" for v in vs) + ")"

    units = "".join(f"    {json.dumps(v.name)}: {json.dumps(v.unit)},\n" for v in REALS + INTEGERS + BOOLEANS)
    return (
        '"""The plant\'s variables for Python: names, order, units. Generated by fmu/variables.py -- do not edit.\n\n'
        "quadnn/layout.py builds the slices and accessors the rest of the package uses from these.\n"
        '"""\n\n'
        f"#: the 18 states x, v, vec(R) (row-major), Omega\nSTATES = {names(STATES)}\n"
        f"#: the diagnostic outputs the loop reads after the states\nDIAGNOSTICS = {names(OUTPUTS)}\n"
        f"#: the FMU's inputs, in the order of one row of the input array\nINPUTS = {names(INPUTS)}\n"
        f"#: unit of every FMU variable (FMI unit names)\nUNITS = {{\n{units}}}\n"
    )


NAMES_PY = HERE.parent / "quadnn" / "_layout_names.py"
GENERATED = {
    HERE / "modelDescription.xml": model_description,
    HERE / "src" / "variables.h": c_header,
    NAMES_PY: py_names,
}


def main(argv: list[str]) -> int:
    check = "--check" in argv
    stale = []
    for path, make in GENERATED.items():
        if not path.parent.exists():  # an installed package without the checkout's quadnn/ beside it
            continue
        text = make()
        if path.exists() and path.read_text() == text:
            continue
        stale.append(path)
        if not check:
            path.write_text(text)
    if check and stale:
        print("out of date:", *map(str, stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
