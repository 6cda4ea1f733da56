"""Parameter sets: one frozen dataclass each, every field with its unit and source.

These are also the Hydra structured-config schemas (see ``quadnn.config``), so a misspelt key or
a wrong type fails at composition; ``validate()`` adds the physical checks Hydra cannot express:
each numeric field declares its allowed range with :func:`~quadnn.ranges.num`, checked by one
function (NaN and inf are never allowed).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, is_dataclass, replace
from typing import Any

from quadnn.allocation import ALLOCATIONS
from quadnn.ranges import ConfigError, check_fields, check_names, from_mapping, num
from quadnn.registry import ARCHITECTURES, CONTROLLERS

__all__ = [
    "ConfigError",
    "Vehicle",
    "GeometricGains",
    "NetworkParams",
    "NetworksParams",
    "ControllerParams",
    "ControllerModel",
    "SimParams",
]

#: the ways to take ``dv`` in dA, ddA (``controller.acceleration``; the laws: quadnn.controllers.acceleration)
ACCELERATIONS = ("measured", "model", "accelerometer")


@dataclass(frozen=True)
class Vehicle:
    """Rigid body and rotors (docs/model.md section 5); these become FMU parameters."""

    m: float = num(4.34, gt=0)  # kg [Lee, Leok & McClamroch 2010]
    J: tuple[float, float, float] = num((0.0820, 0.0845, 0.1377), gt=0, length=3, why="three inertias > 0, kg m^2")
    d_h: float = num(0.315, gt=0)  # m, rotor arm [Lee 2010]
    d_v: float = num(-0.007, gt=-1, lt=1)  # m, b3 coordinate of the discs, < 0 above the CoM [Pounds X-4]
    r_p: float = num(0.165, gt=0)  # m, rotor radius [Pounds X-4]
    chord: float = num(0.018, gt=0)  # m [Pounds X-4]
    N_b: float = num(2.0, ge=1, le=12)  # blades per rotor [Pounds X-4]
    C_la: float = num(5.5, gt=0)  # 1/rad, lift-curve slope [Pounds X-4]
    theta_0: float = num(0.153, gt=0, lt=math.pi / 2)  # rad, blade pitch at 75 % radius [Pounds X-4]
    rho: float = num(1.184, gt=0)  # kg/m^3 [Pounds]
    C_D0: float = num(0.008, ge=0)  # blade profile drag [typical]
    C_alpha: float = num(0.002, ge=0)  # rad/(m/s), flapping [order of magnitude]
    K_beta: float = num(0.25, ge=0)  # N m/rad, hub stiffness [order of magnitude]
    C_d: float = num(0.1, ge=0)  # N/(m/s)^2, body drag [order of magnitude]
    g: float = num(9.81, gt=0)  # m/s^2
    omega_min: float = num(0.0, ge=0)  # rad/s, motor limit (the ESC's, in the plant; the allocation keeps inside it)
    # rad/s, motor limit: ~2.5x hover thrust per rotor (hover ~881 rad/s); at most the FMU's input bound
    omega_max: float = num(1400.0, gt=0, le=1e4)
    # the motors (docs/model.md section 9, eq. motor): zero time constants and no slew limit are the
    # paper's instant rotors; conf/vehicle/ presets with sourced constants turn the lag on
    tau_up: float = num(0.0, ge=0, le=10)  # s, time constant while the rotor speeds up (0: instant)
    tau_down: float = num(0.0, ge=0, le=10)  # s, time constant while it slows down (0: instant)
    omega_dot_max: float = num(0.0, ge=0, le=1e9)  # rad/s^2, slew-rate limit (0: none)
    # per-rotor efficiency on thrust, torque and hub moment: 1 nominal, 0 a rotor that gives no load
    eta: tuple[float, float, float, float] = num((1.0, 1.0, 1.0, 1.0), ge=0, le=1, length=4,
                                                 why="four rotor efficiencies in [0, 1]")  # fmt: skip

    def validate(self, prefix: str = "vehicle") -> None:
        check_fields(self, prefix)
        if not self.omega_min < self.omega_max:
            raise ConfigError(f"{prefix}.omega_min must be < omega_max ({self.omega_min} >= {self.omega_max})")

    def fmu_params(self) -> dict[str, float]:
        """The FMU's parameters of this vehicle, by FMU name (``J`` -> ``J_11..J_33``, ``eta`` -> ``eta_1..4``)."""
        d = asdict(self)
        J, eta = d.pop("J"), d.pop("eta")
        return {**d, "J_11": J[0], "J_22": J[1], "J_33": J[2], **{f"eta_{j + 1}": e for j, e in enumerate(eta)}}


@dataclass(frozen=True)
class GeometricGains:
    """Gains of eqs. A and Mc [Lee, Leok & McClamroch 2010].

    The position gains are per kilogram of vehicle mass: Lee 2010 uses ``k_x = 16 m``, ``k_v = 5.6 m``
    (docs/model.md section 5; 69.4 N/m and 24.3 N s/m at 4.34 kg), so a heavier vehicle keeps
    the same closed-loop poles (natural frequency 4 rad/s, damping 0.7).
    """

    kx_per_kg: float = num(16.0, gt=0)  # (N/m)/kg = 1/s^2: k_x = kx_per_kg m
    kv_per_kg: float = num(5.6, gt=0)  # (N s/m)/kg = 1/s: k_v = kv_per_kg m
    kR: float = num(8.81, gt=0)  # N m/rad
    kOmega: float = num(2.54, gt=0)  # N m s/rad

    def validate(self, prefix: str = "controller.gains") -> None:
        check_fields(self, prefix)


@dataclass(frozen=True)
class NetworkParams:
    """The paper's one-hidden-layer network (Sec. ANN, architecture ``mlp``) and its adaptive-law gains.

    Other architectures define their own parameter dataclass (:mod:`quadnn.nn.approximator`);
    ``architecture`` picks one, and the keys of ``network.position`` / ``network.attitude`` are
    checked against that architecture's fields.
    """

    architecture: str = "mlp"  # registry name, quadnn.nn.approximator.ARCHITECTURES
    activation: str = "sigmoid"  # registry name, quadnn.nn.activations
    hidden: int = num(10, ge=1, le=4096, integer=True)  # N2
    features: str = "state"  # registry name, quadnn.nn.features
    gamma_w: float = num(4.0, gt=0)  # adaptation gain of W (eq. Wdot); docs/choices.md
    gamma_v: float = num(0.2, gt=0)  # adaptation gain of V (eq. Vdot)
    kappa: float = num(0.001, ge=0)  # sigma-modification
    # ||W|| <= W_max (gradient projection). |Delta_bar| = |W^T sigma| <= W_max ||sigma|| <= W_max sqrt(N2 + 1)
    # (sigmoid units in (0, 1) and the bias), so a physical bound on the disturbance sets W_max: the
    # position default 12.8 holds |Delta1_bar| <= 42.5 N, the weight m g of the paper vehicle (the
    # disturbance at 14 m/s is 25.6 N; docs/results.md, "Robust where the baseline flies")
    W_max: float = num(12.8, gt=0)
    V_max: float = num(30.0, gt=0)  # ||V|| <= V_max
    c: float = num(1.0, gt=0)  # c1 (position, < sqrt(k_x/m) = sqrt(kx_per_kg), eq. c10) or c2 (eq. c20)
    init_scale: float = num(0.1, ge=0, le=10)  # std of the seeded initial V; W starts at zero

    def validate(self, prefix: str) -> None:
        check_names(self, prefix)


#: the position network's defaults (i = 1): the paper's inputs [1, x, v]
POSITION_NET = NetworkParams()
#: the attitude network's defaults (i = 2): [1, E(R), Omega]; gains from the scan in docs/choices.md
#: W_max 0.3: |Delta2_bar| <= 0.3 sqrt(11) = 1.0 N m, ~4x the stiff-rotor vehicle's Delta_2 at 8 m/s
ATTITUDE_NET = NetworkParams(features="euler", gamma_w=1.0, gamma_v=0.25, kappa=0.01, W_max=0.3)


def resolve_network(spec: Any, prefix: str, default: Any = POSITION_NET) -> Any:
    """A network's parameters from its config node (a mapping, or an architecture's dataclass).

    The ``architecture`` key (default: the slot's) picks the parameter dataclass
    (:mod:`quadnn.nn.approximator`); keys not given take the slot's ``default`` when it is of
    that architecture, else the architecture's own defaults. An unknown key fails naming the
    allowed ones. Returns the validated dataclass.
    """
    if is_dataclass(spec) and not isinstance(spec, type):
        spec.validate(prefix)  # type: ignore[attr-defined]
        return spec
    arch = dict(spec).get("architecture", default.architecture)
    if arch not in ARCHITECTURES:
        raise ConfigError(f"{prefix}.architecture = {arch!r}: allowed {sorted(ARCHITECTURES)}")
    cls = ARCHITECTURES[arch].Params
    group = prefix.replace(".", "/")  # network.position -> the config group network/position
    hint = f" (to swap this network's architecture with its keys, override the group: {group}={arch})"
    return from_mapping(cls, spec, prefix, default if type(default) is cls else None, f"architecture {arch!r}", hint)


@dataclass(frozen=True)
class NetworksParams:
    """The two networks: ``position`` (i = 1, Delta_bar_1) and ``attitude`` (i = 2, Delta_bar_2).

    In the Hydra schema each is an open mapping (architectures have their own keys), empty by
    default: missing keys take :data:`POSITION_NET` / :data:`ATTITUDE_NET`. After :meth:`resolve`
    each is its architecture's parameter dataclass.
    """

    position: Any = field(default_factory=dict)
    attitude: Any = field(default_factory=dict)

    def resolve(self, prefix: str = "network") -> NetworksParams:
        """Both networks as validated parameter dataclasses; raises ConfigError naming the key."""
        return NetworksParams(
            resolve_network(self.position, f"{prefix}.position", POSITION_NET),
            resolve_network(self.attitude, f"{prefix}.attitude", ATTITUDE_NET),
        )


@dataclass(frozen=True)
class ControllerModel:
    """The vehicle as the controller and its allocation believe it (docs/model.md section 3). A field
    left None takes the vehicle's own value (for ``C_T_prime``, ``C_TQ``: the hover closed form of
    the vehicle's rotors, the FMU's ``C_T_prime``/``C_TQ``); a value is a model error, e.g.
    ``vehicle.m=5.0 controller.model.m=4.34``. Nothing is read back from the plant."""

    m: float | None = num(None, gt=0)  # kg
    J: tuple[float, float, float] | None = num(None, gt=0, length=3, why="three inertias > 0, kg m^2")
    d_h: float | None = num(None, gt=0)  # m, rotor arm
    C_T_prime: float | None = num(None, gt=0)  # N s^2/rad^2, rotor thrust per speed squared (eq. E3)
    C_TQ: float | None = num(None, gt=0)  # m, reaction torque per thrust (eq. E4)

    def validate(self, prefix: str = "controller.model") -> None:
        check_fields(self, prefix, skip_none=True)


@dataclass(frozen=True)
class ControllerParams:
    """Controller choice, the geometric gains every controller here shares, and the controller's own keys.

    ``options`` is an open mapping in the Hydra schema (each controller has its own keys, like the
    networks): :meth:`resolve` checks it against the registered controller's ``Options``
    dataclass (:mod:`quadnn.controllers`) and returns it as that dataclass.
    """

    name: str = "adaptive"  # registry name, quadnn.controllers
    delta_rate: bool = True  # d Delta_bar_1/dt in dA, ddA (docs/model.md section 3); false: neglected
    acceleration: str = "measured"  # dv in dA, ddA: measured (velocity difference) | accelerometer | model (eq. E1)
    allocation: str = "desaturate"  # desaturate (give up yaw, then roll/pitch; keep thrust) | clip (per rotor)
    gains: GeometricGains = field(default_factory=GeometricGains)
    options: Any = field(default_factory=dict)  # the controller's own keys (conf/controller/<name>.yaml)
    model: ControllerModel = field(default_factory=ControllerModel)  # what it believes of the vehicle

    def validate(self, prefix: str = "controller") -> None:
        if self.name not in CONTROLLERS:
            raise ConfigError(f"{prefix}.name = {self.name!r}: allowed {sorted(CONTROLLERS)}")
        for key, allowed in (("acceleration", ACCELERATIONS), ("allocation", ALLOCATIONS)):
            if getattr(self, key) not in allowed:
                raise ConfigError(f"{prefix}.{key} = {getattr(self, key)!r}: allowed {list(allowed)}")
        self.gains.validate(f"{prefix}.gains")
        self.model.validate(f"{prefix}.model")

    def resolve(self, sim: SimParams | None = None, prefix: str = "controller") -> ControllerParams:
        """Validated, with ``options`` as the controller's ``Options`` dataclass (checked against
        ``sim``'s control period where the controller needs it); ConfigError naming the key."""
        self.validate(prefix)
        cls = CONTROLLERS[self.name].Options
        opts = self.options
        if not isinstance(opts, cls):
            opts = from_mapping(cls, opts or {}, f"{prefix}.options", None, f"controller {self.name!r}")
        if sim is not None and hasattr(opts, "check_rate"):
            opts.check_rate(sim.rate, f"{prefix}.options")
        return replace(self, options=opts)


BACKENDS = ("eager", "compiled")
MAX_RATE = 1e5  # Hz
MAX_STEPS = 1e8  # control periods per run (~55 h at 500 Hz)
MAX_SUBSTEPS = 1e9  # plant integrator sub-steps per run
LOG_COLUMNS_ESTIMATE = 90  # columns of a time-series row (the recorder knows the exact number)


@dataclass(frozen=True)
class SimParams:
    """Time grid, seed, backend and the divergence limits of one flight (``conf/sim/default.yaml``)."""

    duration: float = num(25.0, gt=0, le=1e5)  # s
    rate: float = num(500.0, gt=0, le=MAX_RATE, why="Hz; the control rate bounds the work of a run")
    dt_internal: float = num(0.002, ge=1e-6, le=1.0)  # s, largest internal step of the FMU integrator
    seed: int = num(0, ge=0, lt=2**63, integer=True)  # turbulence and initial weights
    transient: float = num(5.0, ge=0)  # s, excluded from the "after transient" metrics
    max_position_error: float = num(10.0, gt=0)  # m, beyond this a run is marked diverged
    log_every: int = num(1, ge=0, integer=True)  # keep every n-th step in the time series (0: none)
    backend: str = "eager"  # "eager" (reference) or "compiled" (AOTInductor, quadnn.compiled.aot)
    start_on_trajectory: bool = True  # v(0) = xd'(0); false: start at rest at xd(0)
    x0_offset: tuple[float, float, float] = num((0.0, 0.0, 0.0), gt=-1e4, lt=1e4, length=3)  # m, start - xd(0)
    max_log_gb: float = num(4.0, gt=0)  # GB, the largest time series a run may allocate
    #: s, from the measurements of period k to its command at the rotors (a multiple of the plant
    #: step; quadnn.sensing)
    compute_delay: float = num(0.0, ge=0, le=1.0)

    def validate(self, prefix: str = "sim") -> None:
        check_fields(self, prefix)
        if self.backend not in BACKENDS:
            raise ConfigError(f"{prefix}.backend = {self.backend!r}: allowed values are {list(BACKENDS)}")
        if not 0 <= self.transient < self.duration:
            raise ConfigError(f"{prefix}.transient = {self.transient!r}: must be in [0, duration)")
        if not self.duration - self.transient >= 1.0 / self.rate * (1 - 1e-9):
            raise ConfigError(
                f"{prefix}.duration = {self.duration!r}: must leave at least one control period "
                f"(1/rate = {1.0 / self.rate:g} s) after sim.transient = {self.transient!r}"
            )
        steps = self.duration * self.rate
        if steps > MAX_STEPS:
            raise ConfigError(
                f"{prefix}.duration * {prefix}.rate = {steps:.3g} control periods: at most {MAX_STEPS:.0e} "
                "(lower sim.duration or sim.rate)"
            )
        substeps = self.duration / min(self.dt_internal, 1.0 / self.rate)
        if substeps > MAX_SUBSTEPS:
            raise ConfigError(
                f"{prefix}.dt_internal = {self.dt_internal!r}: {substeps:.3g} plant sub-steps, at most "
                f"{MAX_SUBSTEPS:.0e} per run (raise sim.dt_internal or lower sim.duration)"
            )
        check_log_memory(self, 1, prefix)


def check_log_memory(sim: SimParams, batch: int, prefix: str = "sim") -> float:
    """The time series' memory for ``batch`` vehicles in GB; ConfigError above ``sim.max_log_gb``."""
    need = log_bytes(batch, sim) / 1e9
    if need > sim.max_log_gb:
        raise ConfigError(
            f"{prefix}.log_every = {sim.log_every!r}: the time series of {batch} vehicle(s) would need {need:.3g} GB, "
            f"above {prefix}.max_log_gb = {sim.max_log_gb:g} (log less often, fly fewer, or raise the limit)"
        )
    return need


def log_bytes(batch: int, sim: SimParams, n_columns: int = LOG_COLUMNS_ESTIMATE) -> float:
    """Memory of the time series of ``batch`` vehicles (float64), before it is allocated."""
    if not sim.log_every:
        return 0.0
    n_log = int(round(sim.duration * sim.rate)) // sim.log_every + 1
    return float(n_log) * batch * n_columns * 8
