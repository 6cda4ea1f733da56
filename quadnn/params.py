"""Parameter sets: one frozen dataclass each, every field with its unit and source.

These are also the Hydra structured-config schemas (see ``quadnn.config``), so a misspelt key or
a wrong type fails at composition; ``validate()`` adds the physical checks Hydra cannot express.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields, is_dataclass
from typing import Any


class ConfigError(ValueError):
    """An invalid configuration value; the message names the key and what is allowed."""


def _positive(obj, *names: str, prefix: str) -> None:
    for n in names:
        v = getattr(obj, n)
        if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
            raise ConfigError(f"{prefix}.{n} = {v!r}: must be a finite number > 0")


@dataclass(frozen=True)
class Vehicle:
    """Rigid body and rotors (shared/DESIGN.md section 5); these become FMU parameters."""

    m: float = 4.34  # kg [Lee, Leok & McClamroch 2010]
    J: tuple[float, float, float] = (0.0820, 0.0845, 0.1377)  # kg m^2, diagonal [Lee 2010]
    d_h: float = 0.315  # m, rotor arm [Lee 2010]
    d_v: float = -0.007  # m, b3 coordinate of the discs, < 0 above the CoM [Pounds X-4]
    r_p: float = 0.165  # m, rotor radius [Pounds X-4]
    chord: float = 0.018  # m [Pounds X-4]
    N_b: float = 2.0  # blades per rotor [Pounds X-4]
    C_la: float = 5.5  # 1/rad, lift-curve slope [Pounds X-4]
    theta_0: float = 0.153  # rad, blade pitch at 75 % radius [Pounds X-4]
    rho: float = 1.184  # kg/m^3 [Pounds]
    C_D0: float = 0.008  # blade profile drag [typical]
    C_alpha: float = 0.002  # rad/(m/s), flapping [order of magnitude]
    K_beta: float = 0.25  # N m/rad, hub stiffness [order of magnitude]
    C_d: float = 0.1  # N/(m/s)^2, body drag [order of magnitude]
    g: float = 9.81  # m/s^2
    omega_min: float = 0.0  # rad/s, motor limit
    omega_max: float = 1400.0  # rad/s, motor limit: ~2.5x hover thrust per rotor (hover ~881 rad/s)

    def validate(self, prefix: str = "vehicle") -> None:
        _positive(self, "m", "d_h", "r_p", "chord", "N_b", "C_la", "theta_0", "rho", "g", "omega_max", prefix=prefix)
        if len(self.J) != 3 or not all(isinstance(j, int | float) and j > 0 for j in self.J):
            raise ConfigError(f"{prefix}.J = {self.J!r}: must be three inertias > 0 (kg m^2)")
        for n in ("C_D0", "C_alpha", "K_beta", "C_d", "omega_min"):
            if not getattr(self, n) >= 0:
                raise ConfigError(f"{prefix}.{n} = {getattr(self, n)!r}: must be >= 0")
        if not self.omega_min < self.omega_max:
            raise ConfigError(f"{prefix}.omega_min must be < omega_max ({self.omega_min} >= {self.omega_max})")

    def fmu_params(self) -> dict[str, float]:
        d = asdict(self)
        J = d.pop("J")
        d.pop("omega_min")
        d.pop("omega_max")
        return {**d, "J_11": J[0], "J_22": J[1], "J_33": J[2]}


@dataclass(frozen=True)
class GeometricGains:
    """Gains of eqs. A and Mc [Lee, Leok & McClamroch 2010]."""

    kx: float = 16.0  # N/m
    kv: float = 5.6  # N s/m
    kR: float = 8.81  # N m/rad
    kOmega: float = 2.54  # N m s/rad

    def validate(self, prefix: str = "controller.gains") -> None:
        _positive(self, "kx", "kv", "kR", "kOmega", prefix=prefix)


@dataclass(frozen=True)
class NetworkParams:
    """The paper's one-hidden-layer network (Sec. ANN, architecture ``mlp``) and its adaptive-law gains.

    Other architectures define their own parameter dataclass (:mod:`quadnn.nn.approximator`);
    ``architecture`` picks one, and the keys of ``network.position`` / ``network.attitude`` are
    checked against that architecture's fields.
    """

    architecture: str = "mlp"  # registry name, quadnn.nn.approximator.ARCHITECTURES
    activation: str = "sigmoid"  # registry name, quadnn.nn.activations
    hidden: int = 10  # N2
    features: str = "state"  # registry name, quadnn.nn.features
    gamma_w: float = 2.0  # adaptation gain of W (eq. Wdot); README, "Choices written down"
    gamma_v: float = 0.2  # adaptation gain of V (eq. Vdot)
    kappa: float = 0.01  # sigma-modification
    W_max: float = 30.0  # ||W|| <= W_max (gradient projection)
    V_max: float = 30.0  # ||V|| <= V_max
    c: float = 1.0  # c1 (position, < sqrt(kx/m), eq. c10) or c2 (attitude, eq. c20)
    init_scale: float = 0.1  # std of the seeded initial V; W starts at zero

    def validate(self, prefix: str) -> None:
        from quadnn.nn.activations import ACTIVATIONS
        from quadnn.nn.features import FEATURES

        if self.activation not in ACTIVATIONS:
            raise ConfigError(f"{prefix}.activation = {self.activation!r}: allowed {sorted(ACTIVATIONS)}")
        if self.features not in FEATURES:
            raise ConfigError(f"{prefix}.features = {self.features!r}: allowed {sorted(FEATURES)}")
        if not (isinstance(self.hidden, int) and self.hidden >= 1):
            raise ConfigError(f"{prefix}.hidden = {self.hidden!r}: must be an integer >= 1")
        _positive(self, "gamma_w", "gamma_v", "W_max", "V_max", "c", prefix=prefix)
        for n in ("kappa", "init_scale"):
            if not getattr(self, n) >= 0:
                raise ConfigError(f"{prefix}.{n} = {getattr(self, n)!r}: must be >= 0")


#: the position network's defaults (i = 1): the paper's inputs [1, x, v]
POSITION_NET = NetworkParams()
#: the attitude network's defaults (i = 2): [1, E(R), Omega]; gains from the scan in the README
ATTITUDE_NET = NetworkParams(features="euler", gamma_w=0.01, gamma_v=0.0025, kappa=0.1, W_max=5.0)


def resolve_network(spec: Any, prefix: str, default: Any = POSITION_NET) -> Any:
    """A network's parameters from its config node (a mapping, or an architecture's dataclass).

    The ``architecture`` key (default: the slot's) picks the parameter dataclass
    (:mod:`quadnn.nn.approximator`); keys not given take the slot's ``default`` when it is of
    that architecture, else the architecture's own defaults. An unknown key fails naming the
    allowed ones. Returns the validated dataclass.
    """
    from quadnn.nn.approximator import ARCHITECTURES

    params: Any
    if is_dataclass(spec) and not isinstance(spec, type):
        params = spec
    else:
        d = dict(spec)
        arch = d.get("architecture", default.architecture)
        if arch not in ARCHITECTURES:
            raise ConfigError(f"{prefix}.architecture = {arch!r}: allowed {sorted(ARCHITECTURES)}")
        cls = ARCHITECTURES[arch].Params
        allowed = [f.name for f in fields(cls)]
        unknown = sorted(set(d) - set(allowed))
        if unknown:
            raise ConfigError(f"{prefix}.{unknown[0]}: not a key of architecture {arch!r}; allowed {allowed}")
        base = asdict(default) if type(default) is cls else {}
        try:
            params = cls(**{**base, **d})
        except TypeError as exc:
            raise ConfigError(f"{prefix}: {exc}") from None
    params.validate(prefix)
    return params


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
class ControllerParams:
    """Controller choice and geometric gains; the adaptive one also uses :class:`NetworksParams`."""

    name: str = "adaptive"  # registry name, quadnn.controllers
    gains: GeometricGains = field(default_factory=GeometricGains)

    def validate(self, prefix: str = "controller") -> None:
        from quadnn.controllers import CONTROLLERS

        if self.name not in CONTROLLERS:
            raise ConfigError(f"{prefix}.name = {self.name!r}: allowed {sorted(CONTROLLERS)}")
        self.gains.validate(f"{prefix}.gains")


BACKENDS = ("eager", "compiled")


@dataclass(frozen=True)
class SimParams:
    """Time grid, seed, backend and the divergence limits of one flight (``conf/sim/default.yaml``)."""

    duration: float = 25.0  # s
    rate: float = 500.0  # Hz, control rate (README, "Choices written down")
    dt_internal: float = 0.002  # s, largest internal step of the FMU integrator (one CF4 step per period)
    seed: int = 0  # turbulence and initial weights
    transient: float = 5.0  # s, excluded from the "after transient" metrics
    max_position_error: float = 10.0  # m, beyond this a run is marked diverged
    log_every: int = 1  # keep every n-th step in the time series (0: no time series)
    backend: str = "eager"  # "eager" (reference) or "compiled" (AOTInductor, quadnn.aot)
    start_on_trajectory: bool = True  # v(0) = xd'(0); false: start at rest at xd(0)
    x0_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)  # m, initial position minus xd(0)

    def validate(self, prefix: str = "sim") -> None:
        _positive(self, "duration", "rate", "dt_internal", "max_position_error", prefix=prefix)
        if not (isinstance(self.log_every, int) and self.log_every >= 0):
            raise ConfigError(f"{prefix}.log_every = {self.log_every!r}: must be an integer >= 0")
        if len(self.x0_offset) != 3:
            raise ConfigError(f"{prefix}.x0_offset = {self.x0_offset!r}: must be three numbers (m)")
        if self.backend not in BACKENDS:
            raise ConfigError(f"{prefix}.backend = {self.backend!r}: allowed values are {list(BACKENDS)}")
        if not 0 <= self.transient < self.duration:
            raise ConfigError(f"{prefix}.transient = {self.transient!r}: must be in [0, duration)")
