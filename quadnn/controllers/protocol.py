"""What a controller is to the control period: the :class:`Controller` protocol and its output."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

from torch import Tensor

from quadnn.tree import PyTree


@dataclass
class ControlOutput:
    """Everything one control evaluation produces; shapes for batch ``*b``."""

    f: Tensor  # (*b,) N, total thrust, eq. f
    M: Tensor  # (*b, 3) N m, eq. Mc
    ex: Tensor  # (*b, 3) m, eq. ex
    ev: Tensor  # (*b, 3) m/s, eq. ev
    eR: Tensor  # (*b, 3), eq. eR
    eOmega: Tensor  # (*b, 3) rad/s, eq. eomega
    Psi: Tensor  # (*b,), eq. Psi
    Rc: Tensor  # (*b, 3, 3)
    Omega_c: Tensor  # (*b, 3) rad/s
    dOmega_c: Tensor  # (*b, 3) rad/s^2
    Delta1_bar: Tensor  # (*b, 3) N
    Delta2_bar: Tensor  # (*b, 3) N m
    dDelta1_bar: Tensor  # (*b, 3) N/s, the rate of Delta1_bar that entered dA (zero without a network)
    ddDelta1_bar: Tensor  # (*b, 3) N/s^2, its second rate that entered ddA (low-passed; zero with the model's)
    #: extra log columns, name -> (*b,) tensor, in the order of ``Controller.log_columns()``
    extra: dict[str, Tensor] = field(default_factory=dict)


@runtime_checkable
class Controller(Protocol):
    """A control law the period runs on either backend.

    ``parameters(dt)`` and ``initial_state(seeds)`` return pytrees of tensors (NamedTuples or
    dataclasses, :mod:`quadnn.tree`) that ``law`` reads by name; the compiled backend flattens
    them generically, so a new gain or a new piece of state is declared in one place.
    ``law`` must be pure and written in batched torch ops without Python branches on tensor
    values, so that it traces into one graph. The period also calls :meth:`on_allocation` once
    the allocation is known and, with ``acceleration = "accelerometer"``, :meth:`with_acceleration`
    before the law; :class:`quadnn.controllers.GeometricController` implements both for a state
    that is, or carries in its ``accel`` field, the measured acceleration's state, so a controller
    built on it keeps the contract by keeping that field.
    """

    name: str
    #: how ``dv`` in dA, ddA is taken: one of :data:`quadnn.params.ACCELERATIONS`
    acceleration: str

    def structure(self) -> tuple:
        """What the law's graph depends on besides tensors (the compiled backend's cache key)."""
        ...

    def plugins(self) -> tuple:
        """Classes and functions whose source the graph is traced from (also in the cache key)."""
        ...

    def parameters(self, dt: float) -> PyTree:
        """The numbers the law reads, a pytree of tensors (graph inputs, not constants)."""
        ...

    def initial_state(self, seeds: Sequence[int]) -> PyTree:
        """Per-vehicle state, a pytree of ``(len(seeds), ...)`` tensors."""
        ...

    def on_allocation(self, state: PyTree, nxt: PyTree, authority: Tensor, thrust: Tensor) -> PyTree:
        """The next state once the allocation is known: ``authority (B,)`` in [0, 1], the share of
        thrust and roll/pitch moment the rotors deliver (the adaptive anti-windup's), ``thrust (B,)``
        N, the collective thrust of the allocated rotor speeds (the measured acceleration's)."""
        ...

    def with_acceleration(self, state: PyTree, a: Tensor) -> PyTree:
        """``state`` with the acceleration ``a (B, 3)`` m/s^2 the flight computer measured this period."""
        ...

    def log_columns(self) -> tuple[str, ...]:
        """Names of the extra log columns the law returns in ``ControlOutput.extra``."""
        ...

    def law(
        self, x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, xd: Tensor, b1d: Tensor, state: PyTree, p: PyTree
    ) -> tuple[ControlOutput, PyTree]:
        """One evaluation: ``x, v, Omega (B, 3)``, ``R (B, 3, 3)``, ``xd (B, 5, 3)``, ``b1d (B, 3, 3)``
        -> the output and the state of the next period."""
        ...
