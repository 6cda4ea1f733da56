"""Geometric tracking control on SE(3) (Lee, Leok & McClamroch 2010), eqs. f, A, Mc, Rc, C, ex-Psi.

With ``Delta1_bar = Delta2_bar = 0`` this is the plain geometric controller; the adaptive
controller passes its networks' estimates. ``Omega_c`` and ``dOmega_c`` are analytic: the jets
of ``A`` (value and two derivatives) come from ``x_d`` up to the 4th derivative, the simplified
model with ``Delta1_bar`` (eq. E1), or the acceleration measured over the last period
(:mod:`quadnn.controllers.acceleration`, the default), and the time derivative of ``Delta1_bar``
(docs/model.md section 3); then ``b3c``, ``C``, ``b2c``, ``b1c`` follow by the product rules
of :mod:`quadnn.jet`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import NamedTuple, TypeAlias

import torch
from torch import Tensor

from quadnn import jet, tree
from quadnn.controllers import acceleration as accel
from quadnn.controllers.protocol import ControlOutput
from quadnn.params import GeometricGains
from quadnn.so3 import matmul, matvec, vee
from quadnn.tree import PyTree

#: the measured acceleration's state: its :class:`~quadnn.controllers.acceleration.Previous`, or
#: ``()`` with ``acceleration = "model"``
AccelState: TypeAlias = accel.Previous | tuple[()]

#: rad/s and rad/s^2: the commanded rate and its derivative are limited in norm (scaled, so the
#: direction is kept and the law stays continuous). b3c = -A/|A| has derivatives ~ dA/|A|, which
#: blow up when the demanded force passes near zero (an updraft in severe turbulence: dOmega_c of
#: thousands of rad/s^2, a 35 N m moment spike, a flip; docs/results.md, "Robust where the baseline flies").
#: 100 rad/s^2 is about the largest roll/pitch acceleration the paper vehicle's rotors give
#: (d_h C'_T omega_max^2 / J_11 = 103 rad/s^2); 6 rad/s is 3x the rate eq. D's analysis assumes.
OMEGA_C_MAX = 6.0
DOMEGA_C_MAX = 100.0


class GeometricParams(NamedTuple):
    """What eqs. f, A, Mc read: the model and the gains, as tensors (0-d, ``J`` (3,))."""

    m: Tensor  # kg
    g: Tensor  # m/s^2
    J: Tensor  # (3,) kg m^2, principal moments (the body axes are principal, docs/model.md section 1)
    gains: GeometricGains  # its fields as 0-d tensors (tree.tensors; a subclass adds gains)
    dt: Tensor  # s, the control period (the measured acceleration's difference quotient)


def geometric_control(
    x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, xd: Tensor, b1d: Tensor,
    p: GeometricParams, Delta1_bar: Tensor, Delta2_bar: Tensor,
    dDelta1_bar: Callable[[Tensor], Tensor] | None = None,
    measured: accel.Measured | None = None,
) -> ControlOutput:  # fmt: skip
    """One evaluation of eqs. f, A, Mc.

    x, v, Omega: (*b, 3); R: (*b, 3, 3); xd: (*b, 5, 3) desired position and 4 derivatives;
    b1d: (*b, 3, 3) heading and 2 derivatives; Delta*_bar: (*b, 3). ``p`` holds tensors (inputs
    of the compiled graph rather than constants baked into it); numbers work too. The position
    gains are per unit mass (``k_x = kx_per_kg m``, Lee 2010's 16 m and 5.6 m), so the
    closed-loop poles do not move with the mass.

    ``dDelta1_bar(dv) -> (*b, 3)``: the time derivative of ``Delta1_bar`` given the model
    acceleration ``dv`` (docs/model.md section 3); it enters ``dA`` and ``ddA``. None: zero.
    ``measured``: the disturbance force in that acceleration and its rate, measured over the
    last periods (:mod:`quadnn.controllers.acceleration`; ``ddA`` then also holds
    ``d^2 Delta1_bar/dt^2`` by a difference quotient). None: the model's, ``Delta1_bar``, with
    its rate, and ``d^2 Delta1_bar/dt^2`` neglected. Both measured in tests/test_estimates.py.
    """
    m, g, J = p.m, p.g, p.J
    kx, kv = p.gains.kx_per_kg * m, p.gains.kv_per_kg * m
    kR, kOmega = p.gains.kR, p.gains.kOmega
    xd0, xd1, xd2, xd3, xd4 = xd.unbind(-2)
    ex = x - xd0  # eq. ex
    ev = v - xd1  # eq. ev
    A = Delta1_bar - kx * ex - kv * ev + m * xd2  # eq. A, without the gravity term ...
    A[..., 2] -= m * g  # ... - m g e3
    Re3 = R[..., 2]  # third column of R: R e3
    f = -(A * Re3).sum(-1)  # eq. f

    # jets of A from m dv = m g e3 - f R e3 - Delta1 with Delta1 measured or the model's Delta1_bar (eq. E1)
    D = Delta1_bar if measured is None else measured.D
    dv = -(f.unsqueeze(-1) * Re3 + D) / m
    dv[..., 2] += g
    dev = dv - xd2
    dD1 = dDelta1_bar(dv) if dDelta1_bar is not None else torch.zeros_like(dv)
    dD, ddD1 = _disturbance_rates(dD1, measured)
    dA = dD1 - kx * ev - kv * dev + m * xd3
    W1, W2, _ = Omega.unbind(-1)
    RWe3 = matvec(R, torch.stack([W2, -W1, torch.zeros_like(W1)], -1))  # d(R e3)/dt = R (Omega x e3)
    df = -((dA * Re3).sum(-1) + (A * RWe3).sum(-1))
    ddev = -(df.unsqueeze(-1) * Re3 + f.unsqueeze(-1) * RWe3 + dD) / m - xd3  # the jerk, with D's rate
    ddA = ddD1 - kx * dev - kv * ddev + m * xd4

    Rc, Omega_c, dOmega_c = attitude_command(torch.stack([A, dA, ddA], dim=-2), b1d)
    Omega_c, dOmega_c = limit_norm(Omega_c, OMEGA_C_MAX), limit_norm(dOmega_c, DOMEGA_C_MAX)

    RtRc = matmul(R.transpose(-1, -2), Rc)
    eR = 0.5 * vee(RtRc.transpose(-1, -2) - RtRc)  # eq. eR: (Rc^T R - R^T Rc)^vee / 2
    RtRcWc = matvec(RtRc, Omega_c)
    eOmega = Omega - RtRcWc  # eq. eomega
    inner = torch.linalg.cross(Omega, RtRcWc, dim=-1) - matvec(RtRc, dOmega_c)
    M = Delta2_bar - kR * eR - kOmega * eOmega + torch.linalg.cross(Omega, J * Omega, dim=-1) - J * inner  # eq. Mc
    Psi = 0.5 * (3.0 - RtRc.diagonal(dim1=-2, dim2=-1).sum(-1))  # eq. Psi
    return ControlOutput(f, M, ex, ev, eR, eOmega, Psi, Rc, Omega_c, dOmega_c, Delta1_bar, Delta2_bar, dD1, ddD1)


def _disturbance_rates(dD1: Tensor, measured: accel.Measured | None) -> tuple[Tensor, Tensor]:
    """The disturbance's rate in the jerk of ``ddA``, and ``d^2 Delta1_bar/dt^2``, given ``dD1``,
    the rate of ``Delta1_bar``."""
    if measured is None:  # the model's: Delta1_bar's rate is the disturbance's; its 2nd derivative neglected
        return dD1, torch.zeros_like(dD1)
    # measured: the disturbance's rate, and d^2 Delta1_bar/dt^2 by the difference of its rates, low-passed
    return measured.dD, accel.estimate_second_rate(measured, dD1)


def limit_norm(w: Tensor, limit: float) -> Tensor:
    """``w (*b, 3)`` scaled down to norm ``limit`` where it is longer."""
    return w * (limit / torch.linalg.vector_norm(w, dim=-1, keepdim=True).clamp_min(limit))


def attitude_command(A: Tensor, b1d: Tensor) -> tuple[Tensor, Tensor, Tensor]:
    """``R_c (*b, 3, 3)``, ``Omega_c``, ``dOmega_c (*b, 3)`` from the jets of ``A`` and ``b1d`` (``(*b, 3, 3)``
    each: value and two derivatives), eqs. Rc, C."""
    b3, _ = jet.normalize(-A)  # b3c = -A/|A|
    b2, _ = jet.normalize(jet.cross(b3, b1d))  # b2c = (b3c x b1d)/|.|, eq. C
    b1 = jet.cross(b2, b3)  # eq. Rc
    # hat(Omega_c) = Rc^T dRc, so Omega_c = (b3.b2', b1.b3', b2.b1'); differentiate once more
    # for dOmega_c: d/dt of the same dot products
    (b10, b11, b12), (b20, b21, b22), (b30, b31, b32) = b1.unbind(-2), b2.unbind(-2), b3.unbind(-2)
    lhs0 = torch.stack([b30, b10, b20], dim=-2)
    lhs1 = torch.stack([b31, b11, b21], dim=-2)
    rhs1 = torch.stack([b21, b31, b11], dim=-2)
    rhs2 = torch.stack([b22, b32, b12], dim=-2)
    Omega_c = (lhs0 * rhs1).sum(-1)
    dOmega_c = (lhs1 * rhs1 + lhs0 * rhs2).sum(-1)
    return torch.stack([b10, b20, b30], dim=-1), Omega_c, dOmega_c


class GeometricController:
    """The plain geometric controller: ``Delta_bar = 0``; no state. A :class:`~quadnn.controllers.protocol.Controller`.

    ``gains`` is any dataclass with at least ``kx, kv, kR, kOmega``; every field becomes a
    tensor of :class:`GeometricParams` ``.gains``, so a subclass adds a gain by adding a field.
    ``acceleration``: ``"measured"`` or ``"model"``, the ``dv`` in ``Omega_c``
    (:mod:`quadnn.controllers.acceleration`); the state is that module's ``Previous`` or ``()``.
    Subclasses keep it as a field of their state and use :meth:`measured` and :meth:`measure`.
    """

    name = "geometric"

    def __init__(
        self,
        m: float,
        J: Sequence[float],
        g: float,
        gains: GeometricGains | None = None,
        acceleration: str = "measured",
    ) -> None:
        self.m, self.J, self.g = float(m), tuple(float(j) for j in J), float(g)
        self.gains = gains if gains is not None else GeometricGains()
        if acceleration not in accel.ACCELERATIONS:
            raise ValueError(f"acceleration = {acceleration!r}: allowed {list(accel.ACCELERATIONS)}")
        self.acceleration = acceleration

    def parameters(self, dt: float) -> PyTree:
        return self.geometric_parameters(dt)

    def geometric_parameters(self, dt: float) -> GeometricParams:
        return GeometricParams(
            tree.tensors(self.m), tree.tensors(self.g), tree.tensors(self.J), tree.tensors(self.gains),
            tree.tensors(float(dt)),
        )  # fmt: skip

    def structure(self) -> tuple:
        return (self.name, self.acceleration)

    def plugins(self) -> tuple:
        return (type(self), accel.measured_disturbance, accel.advance)

    def initial_state(self, seeds: Sequence[int]) -> PyTree:
        return self.acceleration_state(len(seeds))

    def acceleration_state(self, batch: int) -> AccelState:
        """The measured acceleration's state for ``batch`` vehicles (``()`` for the model's)."""
        return accel.initial(batch) if self.acceleration != "model" else ()

    def measured(
        self, prev: AccelState, v: Tensor, R: Tensor, p: GeometricParams, model: Tensor
    ) -> accel.Measured | None:
        """``measured`` for :func:`geometric_control`, or None (the model's acceleration)."""
        if not isinstance(prev, accel.Previous):  # the model's acceleration: its state is ()
            return None
        return accel.measured_disturbance(prev, v, R, p.m, p.g, p.dt, model, self.acceleration == "accelerometer")

    def measure(
        self, prev: AccelState, v: Tensor, out: ControlOutput, R: Tensor, measured: accel.Measured | None
    ) -> AccelState:
        """The acceleration state for the next period (``measured``: what :meth:`measured` gave)."""
        if measured is None or not isinstance(prev, accel.Previous):
            return ()
        return accel.advance(prev, v, out.f, R, measured, out.dDelta1_bar, out.ddDelta1_bar)

    def log_columns(self) -> tuple[str, ...]:
        return ()

    def on_allocation(self, state: PyTree, nxt: PyTree, authority: Tensor, thrust: Tensor) -> PyTree:
        """The next state once the allocation is known: ``authority (B,)`` in [0, 1], the share of
        the command the rotors deliver (:mod:`quadnn.allocation`; the adaptive controller's
        anti-windup reads it), and ``thrust (B,)`` N, the collective thrust of the allocated rotor
        speeds, which the measured acceleration takes (:func:`~quadnn.controllers.acceleration.delivered`)."""
        return self.delivered(nxt, thrust)

    def delivered(self, nxt: PyTree, thrust: Tensor) -> PyTree:
        """``nxt`` with the allocated ``thrust (B,)`` in its measured acceleration's state: the
        state itself (this class) or its ``accel`` field (the controllers built on this one)."""
        return self._in_acceleration_state(nxt, lambda prev: accel.delivered(prev, thrust))

    def with_acceleration(self, state: PyTree, a: Tensor) -> PyTree:
        """``state`` with the acceleration ``a (B, 3)`` m/s^2 the flight computer measured this period
        (``acceleration = "accelerometer"``; the period calls it before :meth:`law`)."""
        return self._in_acceleration_state(state, lambda prev: accel.with_acceleration(prev, a))

    def _in_acceleration_state(self, state: PyTree, fn: Callable[[accel.Previous], accel.Previous]) -> PyTree:
        """``state`` with ``fn`` applied to its measured acceleration's state: the state itself (this
        class) or its ``accel`` field (the controllers built on this one); unchanged for the model's."""
        if self.acceleration == "model":
            return state
        if isinstance(state, accel.Previous):
            return fn(state)
        return state._replace(accel=fn(state.accel))

    def law(
        self, x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, xd: Tensor, b1d: Tensor, state: PyTree, p: PyTree
    ) -> tuple[ControlOutput, PyTree]:
        z = torch.zeros_like(x)
        meas = self.measured(state, v, R, p, z)
        out = geometric_control(x, v, R, Omega, xd, b1d, p, z, z, None, meas)
        return out, self.measure(state, v, out, R, meas)
