"""The FMU's variables: one table, the single source of truth.

``python fmu/variables.py`` writes ``fmu/modelDescription.xml`` and ``fmu/src/variables.h``
from it; both are committed so that the FMU's ``sources/`` rebuild without Python, and a test
checks that they are up to date. Value references are the row order within each type.

Every parameter carries a unit and its source (docs/model.md section 5).
"""

from __future__ import annotations

import json
import math
import sys
import uuid
from dataclasses import dataclass, replace
from pathlib import Path
from xml.sax.saxutils import quoteattr

HERE = Path(__file__).resolve().parent
MODEL_IDENTIFIER = "QuadrotorWind"
SOURCE_FILES = ("fmi2.c", "quadrotor.c", "lanes.c")


@dataclass(frozen=True)
class Var:
    """One FMI scalar variable."""

    name: str
    kind: str  # param | input | state | output | derivative | calculated
    unit: str
    description: str
    start: float | None = None
    positive: bool = False  # a parameter that must be > 0 (min is inclusive; 0 itself is rejected by the FMU)
    derivative_of: str | None = None
    min: float | None = None  # inclusive bounds, in the XML and checked by fmi2SetReal
    max: float | None = None
    nominal: float | None = None  # scale for solvers (FMI nominal)
    tunable: bool = False  # a parameter an importer may set between steps (FMI variability="tunable")


def _vec(prefix: str, kind: str, unit: str, what: str, n: int = 3, start=None) -> list[Var]:
    starts = start if start is not None else [None] * n
    return [Var(f"{prefix}_{i + 1}", kind, unit, f"{what}, component {i + 1}", starts[i]) for i in range(n)]


_R_NAMES = [f"R_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
_EYE = [1.0 if i == j else 0.0 for i in range(3) for j in range(3)]

OMEGA_MAX = 1e4  # rad/s, the input bound: ~11x hover, beyond any motor (tip speed 1650 m/s)
VW_MAX = 200.0  # m/s, the wind input bound
PARAMETERS: list[Var] = [
    Var("m", "param", "kg", "vehicle mass [Lee, Leok & McClamroch 2010]", 4.34, True, tunable=True),
    Var("J_11", "param", "kg.m2", "inertia about b1 [Lee 2010]", 0.0820, True, tunable=True),
    Var("J_22", "param", "kg.m2", "inertia about b2 [Lee 2010]", 0.0845, True, tunable=True),
    Var("J_33", "param", "kg.m2", "inertia about b3 [Lee 2010]", 0.1377, True, tunable=True),
    Var("d_h", "param", "m", "horizontal rotor offset from the centre of mass [Lee 2010]", 0.315, True),
    Var(
        "d_v",
        "param",
        "m",
        "b3 coordinate of the rotor discs, < 0 above the CoM [Pounds X-4]",
        -0.007,
        min=-1.0,
        max=1.0,
    ),
    Var("r_p", "param", "m", "rotor radius [Pounds X-4]", 0.165, True),
    Var("chord", "param", "m", "blade chord c [Pounds X-4]", 0.018, True),
    Var("N_b", "param", "1", "number of blades per rotor [Pounds X-4]", 2.0, True, min=1.0, max=12.0),
    Var("C_la", "param", "1/rad", "blade lift-curve slope C_l_alpha [Pounds X-4]", 5.5, True),
    Var("theta_0", "param", "rad", "blade pitch at 75 % radius [Pounds X-4]", 0.153, True, max=math.pi / 2),
    Var("rho", "param", "kg/m3", "air density [Pounds]", 1.184, True),
    Var("C_D0", "param", "1", "blade profile drag coefficient (>= 0) [typical]", 0.008, min=0.0),
    Var("C_alpha", "param", "rad.s/m", "flapping-angle coefficient (>= 0) [order of magnitude]", 0.002, min=0.0),
    Var("K_beta", "param", "N.m/rad", "hub stiffness of the blade (>= 0) [order of magnitude]", 0.25, min=0.0),
    Var(
        "C_d",
        "param",
        "kg/m",
        "body drag coefficient, N/(m/s)^2 (>= 0) [order of magnitude]",
        0.1,
        min=0.0,
        tunable=True,
    ),
    Var("g", "param", "m/s2", "gravitational acceleration", 9.81, True),
    Var("dt_internal", "param", "s", "largest internal step of the Co-Simulation integrator", 1e-3, True, max=1.0),
    Var(
        "max_substeps",
        "param",
        "1",
        "most internal steps one fmi2DoStep may take (bounded work per call; beyond it the call fails naming the step)",
        1e6,
        True,
        min=1.0,
        max=1e12,
    ),
    # motors and rotor faults (docs/model.md section 9): first-order lag with separate up and down
    # time constants, a slew-rate limit and the speed limits of the ESC; zero time constants and no
    # slew limit are today's instant rotors (the paper's vehicle)
    Var(
        "tau_up",
        "param",
        "s",
        "motor time constant while speeding up (0: instant) [RotorPy, PX4 SIH]",
        0.0,
        min=0.0,
        max=10.0,
        tunable=True,
    ),
    Var(
        "tau_down",
        "param",
        "s",
        "motor time constant while slowing down (0: instant) [RotorS Iris]",
        0.0,
        min=0.0,
        max=10.0,
        tunable=True,
    ),
    Var(
        "omega_dot_max",
        "param",
        "rad/s2",
        "slew-rate limit of the rotor speed (0: no limit)",
        0.0,
        min=0.0,
        max=1e9,
        tunable=True,
    ),
    Var(
        "omega_min",
        "param",
        "rad/s",
        "lowest rotor speed the ESC runs (commands below are raised to it)",
        0.0,
        min=0.0,
        max=OMEGA_MAX,
        tunable=True,
    ),
    Var(
        "omega_max",
        "param",
        "rad/s",
        "highest rotor speed the ESC runs (commands above are cut to it) [the paper vehicle's motor limit]",
        1400.0,
        min=0.0,
        max=OMEGA_MAX,
        tunable=True,
    ),
    *[
        Var(
            f"eta_{j}",
            "param",
            "1",
            f"efficiency of rotor {j} on its thrust, torque and hub moment "
            "(1 nominal, 0 no load: a stopped or lost rotor)",
            1.0,
            min=0.0,
            max=1.0,
            tunable=True,
        )
        for j in (1, 2, 3, 4)
    ],
    *_vec("x0", "param", "m", "initial position (inertial)", start=[0.0] * 3),
    *_vec("v0", "param", "m/s", "initial velocity (inertial)", start=[0.0] * 3),
    *[
        Var(f"R0_{n[2:]}", "param", "1", f"initial attitude, entry {n[2:]} (body to inertial)", s)
        for n, s in zip(_R_NAMES, _EYE, strict=True)
    ],
    *_vec("Omega0", "param", "rad/s", "initial body angular velocity", start=[0.0] * 3),
]


def hover_speed(params: list[Var]) -> float:
    """Rotor speed for hover in still air with the parameters' start values, rad/s: the closed form
    of quadrotor.c (qw_derive), in the same order of operations (tests compare it with the FMU's
    ``omega_hover``)."""
    p = {v.name: v.start for v in params}
    s = p["N_b"] * p["chord"] / (math.pi * p["r_p"])
    c = 0.5 * s * p["C_la"]
    lam = (-0.5 * c + math.sqrt(0.25 * c * c + 8.0 * c * p["theta_0"] / 3.0)) / 4.0
    ct_prime = 2.0 * lam * lam * p["rho"] * (math.pi * p["r_p"] * p["r_p"]) * p["r_p"] * p["r_p"]
    return math.sqrt(p["m"] * p["g"] / (4.0 * ct_prime))


_HOVER = hover_speed(PARAMETERS)
INPUTS: list[Var] = [
    *[
        Var(
            f"omega_{j}",
            "input",
            "rad/s",
            f"commanded speed of rotor {j} (>= 0; starts at hover for the default vehicle)",
            _HOVER,
            min=0.0,
            max=OMEGA_MAX,
            nominal=1000.0,
        )
        for j in (1, 2, 3, 4)
    ],
    *[
        replace(v, min=-VW_MAX, max=VW_MAX)
        for v in _vec("vw", "input", "m/s", "wind velocity at the centre of mass (inertial)", start=[0.0] * 3)
    ],
    # a wind field over the airframe (docs/model.md section 11): the wind at rotor j's hub minus vw,
    # dvw_ji its component i; all zero (the start) is a uniform field, the model of vw alone to the bit
    *[
        Var(
            f"dvw_{j}{i}",
            "input",
            "m/s",
            f"wind at rotor {j}'s hub minus vw (inertial), component {i}; 0: uniform wind",
            0.0,
            min=-VW_MAX,
            max=VW_MAX,
        )
        for j in (1, 2, 3, 4)
        for i in (1, 2, 3)
    ],
]

STATES: list[Var] = [
    *_vec("x", "state", "m", "position of the centre of mass (inertial)"),
    *_vec("v", "state", "m/s", "velocity (inertial)"),
    *[Var(n, "state", "1", f"attitude, entry {n[2:]} (body to inertial)") for n in _R_NAMES],
    *_vec("Omega", "state", "rad/s", "body angular velocity"),
    *[
        Var(f"omega_r_{j}", "state", "rad/s", f"speed of rotor {j} (starts at its clipped command)")
        for j in (1, 2, 3, 4)
    ],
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
    Var("C_T_prime", "calculated", "N.s2/rad2", "controller thrust constant C'_T from the hover closed form"),
    Var("C_TQ", "calculated", "m", "controller torque-to-thrust ratio from the hover closed form"),
    Var(
        "omega_hover",
        "calculated",
        "rad/s",
        "rotor speed for hover in still air, m g = 4 C'_T w^2; computed "
        "from the parameters on every parameter change (readable from instantiation on, for the defaults "
        "the inputs' start value)",
    ),
]

REALS: list[Var] = PARAMETERS + INPUTS + STATES + DERIVATIVES + OUTPUTS + CALCULATED
INTEGERS: list[Var] = [
    Var("inflow_failures", "output", "", "inflow solves that hit the iteration cap so far"),
]
BOOLEANS: list[Var] = [
    Var("aero", "param", "", "blade-element wind model on; off: the plant equals the controller model", 1.0),
]

#: the model's GUID follows the variable table (names, kinds, units, starts, bounds): an FMU built
#: from another table has another GUID, so importers never pair a binary with a foreign description
GUID = "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, "quadnn/" + repr(REALS + INTEGERS + BOOLEANS))) + "}"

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
    "N.s2/rad2": (1, 1, 0, -2),
    "kg/m": (1, -1, 0, 0),
    "kg/m3": (1, -3, 0, 0),
}


def _c_ident(name: str) -> str:
    return name.replace("der(", "der_").replace(")", "")


def _units_and_log_categories() -> list[str]:
    """The unit definitions' body and the log categories (the same in FMI 2.0 and 3.0)."""
    out = []
    for name, (kg, m, s, rad) in UNITS.items():
        attrs = "".join(f' {k}="{e}"' for k, e in (("kg", kg), ("m", m), ("s", s), ("rad", rad)) if e)
        out.append(f'    <Unit name="{name}"><BaseUnit{attrs}/></Unit>')
    return out + [
        "  </UnitDefinitions>",
        "  <LogCategories>",
        '    <Category name="logStatusError" description="errors"/>',
        '    <Category name="logStatusWarning" description="warnings"/>',
        '    <Category name="logCalls" description="every FMI call"/>',
        "  </LogCategories>",
    ]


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
        f'  <ModelExchange modelIdentifier="{MODEL_IDENTIFIER}" canNotUseMemoryManagementFunctions="true"'
        ' canGetAndSetFMUstate="true" canSerializeFMUstate="true">',
        f"    <SourceFiles>{src}\n    </SourceFiles>",
        "  </ModelExchange>",
        f'  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true"'
        ' canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true">',
        f"    <SourceFiles>{src}\n    </SourceFiles>",
        "  </CoSimulation>",
        "  <UnitDefinitions>",
    ]
    out += _units_and_log_categories()
    out += [
        # hovers with the start values (inputs at omega_hover); the tolerance keeps Model Exchange's R on
        # SO(3) to ~1e-10 with a variable-step solver (model.h, QW_SO3_GAIN; docs/fmu.md)
        '  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.002" tolerance="1e-10"/>',
        "  <ModelVariables>",
    ]
    index = {}

    def emit(v: Var, vref: int, typ: str) -> None:
        index[v.name] = len(index) + 1
        if v.kind == "param":
            attrs = f'causality="parameter" variability="{"tunable" if v.tunable else "fixed"}" initial="exact"'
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
            lo = v.min if v.min is not None else (0.0 if v.positive else None)
            for key, val in (("min", lo), ("max", v.max), ("nominal", v.nominal)):
                if val is not None:
                    extra += f' {key}="{val!r}"'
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

    def unknown(v: Var, deps: list[str]) -> str:
        ids = " ".join(str(i) for i in sorted(index[d] for d in deps))
        return f'      <Unknown index="{index[v.name]}" dependencies="{ids}"/>'

    out += [unknown(v, run_dependencies(v)) for v in outputs]
    out += ["    </Outputs>", "    <Derivatives>"]
    out += [unknown(v, run_dependencies(v)) for v in DERIVATIVES]
    out += ["    </Derivatives>", "    <InitialUnknowns>"]
    initial = sorted(outputs + DERIVATIVES + CALCULATED, key=lambda v: index[v.name])
    out += [unknown(v, initial_dependencies(v)) for v in initial]
    out += ["    </InitialUnknowns>", "  </ModelStructure>", "</fmiModelDescription>", ""]
    return "\n".join(out)


_V = [f"v_{i}" for i in (1, 2, 3)]
_OMEGA = [f"Omega_{i}" for i in (1, 2, 3)]
_VW = [v.name for v in INPUTS if v.name.startswith("vw")]
_COMMANDS = [v.name for v in INPUTS if v.name.startswith("omega")]
#: the rotor speed of rotor j: its state, and its command, which acts at once where the time
#: constant on that side is zero (the default): ModelStructure must hold for every value of the
#: tunable time constants, so the command is listed wherever the rotor speed is read
_ROTORS = [v.name for v in STATES if v.name.startswith("omega_r")] + _COMMANDS
#: what the rotor aerodynamics and the force and moment read: the airspeed (v - vw, in the body
#: frame through R), the body rate, and the rotor speeds; never the position (no ground effect)
_AERO = _V + _R_NAMES + _OMEGA + _VW


def _hub(j: str) -> list[str]:
    """The hub-wind offsets of rotor ``j`` (``"1"`` .. ``"4"``): its own aerodynamics read them."""
    return [f"dvw_{j}{i}" for i in "123"]


_HUBS = [n for j in "1234" for n in _hub(j)]


def run_dependencies(v: Var) -> list[str]:
    """The knowns (inputs, states) an output or a derivative depends on directly (FMI 2.0 2.2.8).

    A state is an output that depends only on itself: no input reaches it without integration,
    so coupling a vehicle's ``v`` to another's (or its own) ``vw`` makes no algebraic loop.
    """
    if v.kind == "state":
        return [v.name]
    if v.name == "inflow_failures":  # a counter updated by the integration, not by the current inputs
        return []
    if v.kind == "derivative":
        s = v.derivative_of or ""
        if s.startswith("x_"):
            return ["v_" + s[2:]]  # eq. EC1
        if s.startswith("R_"):
            return _R_NAMES + _OMEGA  # eq. EC3 and its SO(3)-stabilising term (all of R)
        if s.startswith("omega_r_"):
            return [s, "omega_" + s[8:]]  # eq. motor: the rotor's own speed and command
        return _AERO + _HUBS + _ROTORS  # eqs. EC2, EC4
    for j in "1234":  # one rotor's own outputs read its own speed and its own hub's air only
        if v.name in (f"T_{j}", f"Q_{j}", f"C_T_{j}", f"lambda_{j}", f"alpha_{j}"):
            return _AERO + _hub(j) + [f"omega_r_{j}", f"omega_{j}"]
    return _AERO + _HUBS + _ROTORS  # F, M, Delta1, Delta2, inflow_residual


_PHYSICS = [v.name for v in PARAMETERS if not v.name.startswith(("x0", "v0", "R0", "Omega0", "dt_internal",
                                                                    "max_substeps"))]  # fmt: skip
_INITIAL_STATE = {"x": "x0", "v": "v0", "R": "R0", "Omega": "Omega0"}


def _initial_knowns(state: str) -> list[str]:
    """What a state's initial value is set from: its start parameter (``x_1`` <- ``x0_1``); a rotor
    speed starts at its command clipped to the ESC's range."""
    if state.startswith("omega_r_"):
        return [f"omega_{state[8:]}", "omega_min", "omega_max"]
    base, _, i = state.partition("_")
    return [f"{_INITIAL_STATE[base]}_{i}"]


def initial_dependencies(v: Var) -> list[str]:
    """The knowns at initialisation (inputs, parameters with ``initial="exact"``) an initial unknown
    depends on: a state on its start parameter; the rest on what it depends on while running,
    states replaced by their start parameters, plus the vehicle's parameters if it reads the model."""
    if v.kind == "calculated":
        return _PHYSICS
    state_names = {s.name for s in STATES}
    deps = [k for d in run_dependencies(v) for k in (_initial_knowns(d) if d in state_names else [d])]
    kinematic = v.kind == "state" or (v.derivative_of or "").startswith(("x_", "R_"))
    return sorted(set(deps + ([] if kinematic or v.name == "inflow_failures" else _PHYSICS + ["aero"])))


def c_header() -> str:
    """The C header with value references, start values, names and checks."""
    kinds = {"param": 0, "input": 1, "state": 2, "derivative": 3, "output": 4, "calculated": 5}
    lines = [
        "/* Generated by fmu/variables.py -- do not edit. */",
        "#ifndef QW_VARIABLES_H",
        "#define QW_VARIABLES_H",
        "",
        "#include <math.h>",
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
    lines += ["};", "static const double qw_real_min[QW_N_REAL] = {"]
    lines += [f"    {v.min if v.min is not None else '-HUGE_VAL'}, /* {v.name} */" for v in REALS]
    lines += ["};", "static const double qw_real_max[QW_N_REAL] = {"]
    lines += [f"    {v.max if v.max is not None else 'HUGE_VAL'}, /* {v.name} */" for v in REALS]
    lines += ["};", "static const unsigned char qw_real_positive[QW_N_REAL] = {"]
    lines += ["    " + ", ".join("1" if v.positive else "0" for v in REALS)]
    lines += ["};", "static const unsigned char qw_real_tunable[QW_N_REAL] = {"]
    lines += ["    " + ", ".join("1" if v.tunable else "0" for v in REALS)]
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

    def bound(x: float | None, default: float) -> str:
        v = float(default if x is None else x)
        return repr(v) if math.isfinite(v) else f'float("{v}")'

    tunable = "".join(
        f"    {json.dumps(v.name)}: ({bound(v.min, -math.inf)}, {bound(v.max, math.inf)}, {v.positive}),\n"
        for v in PARAMETERS
        if v.tunable
    )
    members = {v.name: "".join(f"        {json.dumps(m.name)},\n" for m in v.members) for v in variables3() if v.dims}
    arrays = "".join(f"    {json.dumps(name)}: (\n{ms}    ),\n" for name, ms in members.items())
    return (
        '"""The plant\'s variables for Python: names, order, units. Generated by fmu/variables.py -- do not edit.\n\n'
        "quadnn/layout.py builds the slices and accessors the rest of the package uses from these.\n"
        '"""\n\n'
        f"#: the {len(STATES)} states x, v, vec(R) (row-major), Omega, omega_r\nSTATES = {names(STATES)}\n"
        f"#: the diagnostic outputs the loop reads after the states\nDIAGNOSTICS = {names(OUTPUTS)}\n"
        f"#: the FMU's inputs, in the order of one row of the input array\nINPUTS = {names(INPUTS)}\n"
        f"#: unit of every FMU variable (FMI unit names)\nUNITS = {{\n{units}}}\n"
        "#: the tunable parameters (set between steps, e.g. by timed events) -> (min, max, must be > 0)\n"
        f"TUNABLE = {{\n{tunable}}}\n"
        "#: FMI 3.0 (QuadrotorWind3.fmu): each array variable -> the FMI 2.0 scalars it holds, in order\n"
        f"ARRAYS_3 = {{\n{arrays}}}\n"
    )


# ---------------------------------------------------------------- FMI 3.0 (QuadrotorWind3.fmu)
#: scalar families that become one FMI 3.0 array variable (the rest stay scalars)
ARRAY_BASES = {"x", "v", "R", "Omega", "omega", "omega_r", "eta", "vw", "dvw", "x0", "v0", "R0", "Omega0", "J", "T",
               "Q", "C_T", "lambda", "alpha", "F", "M", "Delta1", "Delta2"}  # fmt: skip
MODEL_IDENTIFIER_3 = MODEL_IDENTIFIER + "3"


@dataclass(frozen=True)
class Var3:
    """One FMI 3.0 variable: a scalar of the 2.0 table, or an array of a family of them."""

    name: str
    type: str  # Float64 | Int32 | Boolean
    members: tuple[Var, ...]
    dims: tuple[int, ...]  # () for a scalar


def _base(name: str) -> str:
    if name.startswith("der(") and name.endswith(")"):
        inner = _base(name[4:-1])
        return f"der({inner})" if inner != name[4:-1] else name
    head, sep, tail = name.rpartition("_")
    return head if sep and tail.isdigit() and head in ARRAY_BASES else name


def variables3() -> list[Var3]:
    """The FMI 3.0 variables in value-reference order: Float64 (with ``time`` last), Int32, Boolean."""
    out: list[Var3] = []
    for typ, table in (("Float64", REALS), ("Int32", INTEGERS), ("Boolean", BOOLEANS)):
        groups: dict[str, list[Var]] = {}
        for v in table:
            groups.setdefault(_base(v.name), []).append(v)
        for name, members in groups.items():
            square = name in ("R", "R0", "der(R)")
            dims = (
                (3, 3)
                if square
                else (4, 3)
                if name == "dvw"
                else ((len(members),) if len(members) > 1 or name != members[0].name else ())
            )
            out.append(Var3(name, typ, tuple(members), dims))
        if typ == "Float64":
            out.append(Var3("time", "Float64", (), ()))
    return out


def _vr3() -> dict[str, int]:
    return {v.name: i for i, v in enumerate(variables3())}


def _group_of() -> dict[str, str]:
    return {m.name: v.name for v in variables3() for m in v.members}


def _deps3(deps: list[str]) -> str:
    group, vr = _group_of(), _vr3()
    return " ".join(str(i) for i in sorted({vr[group[d]] for d in deps}))


def model_description_3() -> str:
    """The modelDescription.xml of the FMI 3.0 FMU (Model Exchange and Co-Simulation, arrays)."""
    vr = _vr3()
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<fmiModelDescription fmiVersion="3.0" modelName="{MODEL_IDENTIFIER}" instantiationToken="{GUID}"',
        '  description="Quadrotor on SE(3) with a blade-element wind model (Bisheban and Lee), FMI 3.0"',
        '  generationTool="quadnn fmu/variables.py" variableNamingConvention="flat">',
        f'  <ModelExchange modelIdentifier="{MODEL_IDENTIFIER_3}" canGetAndSetFMUState="true"'
        ' canSerializeFMUState="true"/>',
        f'  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER_3}" canHandleVariableCommunicationStepSize="true"'
        ' canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"/>',
        "  <UnitDefinitions>",
    ]
    out += _units_and_log_categories()
    out += [
        '  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.002" tolerance="1e-10"/>',
        "  <ModelVariables>",
    ]
    out += [_variable3(v, vr) for v in variables3()]
    out += ["  </ModelVariables>", "  <ModelStructure>"]
    v3 = {v.name: v for v in variables3()}
    outputs = [v for v in variables3() if v.members and v.members[0].kind in ("state", "output")]
    out += [f'    <Output valueReference="{vr[v.name]}" dependencies="{_deps3(_union(v, run_dependencies))}"/>'
            for v in outputs]  # fmt: skip
    ders = [v for v in variables3() if v.members and v.members[0].kind == "derivative"]
    out += [f'    <ContinuousStateDerivative valueReference="{vr[v.name]}" '
            f'dependencies="{_deps3(_union(v, run_dependencies))}"/>' for v in ders]  # fmt: skip
    initial = [v for v in outputs + ders if v.members[0].kind != "state"] + [
        v3[n] for n in ("C_T_prime", "C_TQ", "omega_hover")]  # fmt: skip
    initial += [v for v in outputs if v.members[0].kind == "state"]
    out += [f'    <InitialUnknown valueReference="{vr[v.name]}" '
            f'dependencies="{_deps3(_union(v, initial_dependencies))}"/>'
            for v in sorted(initial, key=lambda v: vr[v.name])]  # fmt: skip
    out += ["  </ModelStructure>", "</fmiModelDescription>", ""]
    return "\n".join(out)


def _union(v: Var3, deps: object) -> list[str]:
    return sorted({d for m in v.members for d in deps(m)})  # type: ignore[operator]


def _variable3(v: Var3, vr: dict[str, int]) -> str:
    if v.name == "time":
        return (
            f'    <Float64 name="time" valueReference="{vr["time"]}" causality="independent" variability="continuous"'
            ' description="simulation time" unit="s"/>'
        )
    m = v.members[0]
    kind_attrs = {
        "param": f'causality="parameter" variability="{"tunable" if m.tunable else "fixed"}"',
        "input": 'causality="input" variability="continuous"',
        "calculated": 'causality="calculatedParameter" variability="fixed" initial="calculated"',
        "derivative": 'causality="local" variability="continuous" initial="calculated"',
        "state": 'causality="output" variability="continuous" initial="calculated"',
        "output": 'causality="output" variability="continuous" initial="calculated"',
    }[m.kind]
    if v.type == "Int32":
        kind_attrs = 'causality="output" variability="discrete" initial="calculated"'
    attrs = [f'name={quoteattr(v.name)}', f'valueReference="{vr[v.name]}"', kind_attrs,
             f"description={quoteattr(_description3(v))}"]  # fmt: skip
    if v.type == "Float64":
        if m.unit:
            attrs.append(f'unit="{m.unit}"')
        if m.derivative_of:
            attrs.append(f'derivative="{vr[_group_of()[m.derivative_of]]}"')
        lo = m.min if m.min is not None else (0.0 if m.positive else None)
        for key, val in (("min", lo), ("max", m.max), ("nominal", m.nominal)):
            if val is not None:
                attrs.append(f'{key}="{val!r}"')
        if m.start is not None:
            attrs.append('start="' + " ".join(repr(float(x.start)) for x in v.members) + '"')  # type: ignore[arg-type]
    elif v.type == "Boolean":
        attrs.append(f'start="{"true" if m.start else "false"}"')
    dims = "".join(f'<Dimension start="{d}"/>' for d in v.dims)
    return f"    <{v.type} {' '.join(attrs)}" + (f">{dims}</{v.type}>" if dims else "/>")


def _description3(v: Var3) -> str:
    """A scalar's description, or an array's (its first member's, about all of them)."""
    d = v.members[0].description
    if not v.dims:
        return d
    for a, b in (
        (", component 1", ""),
        (", entry 11", ""),
        ("rotor 1", "rotors 1..4"),
        ("about b1", "about b1, b2, b3"),
    ):
        d = d.replace(a, b)
    return d


def c_header_3() -> str:
    """``variables3.h``: each FMI 3.0 value reference's type, first 2.0 value reference and count."""
    types = {"Float64": "QW3_FLOAT64", "Int32": "QW3_INT32", "Boolean": "QW3_BOOLEAN"}
    idx2 = {**{v.name: i for i, v in enumerate(REALS)}, **{v.name: i for i, v in enumerate(INTEGERS)},
            **{v.name: i for i, v in enumerate(BOOLEANS)}}  # fmt: skip
    vs = variables3()
    for v in vs:  # an array's members are consecutive in the 2.0 table
        assert (
            [idx2[m.name] for m in v.members]
            == list(range(idx2[v.members[0].name], idx2[v.members[0].name] + len(v.members)))
            if v.members
            else True
        )
    lines = ["/* Generated by fmu/variables.py -- do not edit. */", "#ifndef QW_VARIABLES3_H",
             "#define QW_VARIABLES3_H", "", "enum { QW3_FLOAT64 = 0, QW3_INT32, QW3_BOOLEAN, QW3_TIME };",
             f"#define QW3_N_VARIABLES {len(vs)}", f"#define QW3_NX {len(STATES)}",
             f"#define QW3_VR_TIME {_vr3()['time']}", "",
             "static const unsigned char qw3_type[QW3_N_VARIABLES] = {"]  # fmt: skip
    lines += [f"    {types[v.type] if v.members else 'QW3_TIME'}, /* {v.name} */" for v in vs]
    lines += ["};", "static const unsigned qw3_first[QW3_N_VARIABLES] = {"]
    lines += [f"    {idx2[v.members[0].name] if v.members else 0}, /* {v.name} */" for v in vs]
    lines += ["};", "static const unsigned qw3_count[QW3_N_VARIABLES] = {"]
    lines += [f"    {len(v.members)}, /* {v.name} */" for v in vs]
    lines += ["};", "", "#endif", ""]
    return "\n".join(lines)


NAMES_PY = HERE.parent / "quadnn" / "_layout_names.py"
GENERATED = {
    HERE / "modelDescription.xml": model_description,
    HERE / "src" / "variables.h": c_header,
    HERE / "modelDescription3.xml": model_description_3,
    HERE / "src" / "variables3.h": c_header_3,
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
