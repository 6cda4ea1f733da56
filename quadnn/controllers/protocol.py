"""What a controller is to the control period: the :class:`Controller` protocol and its output."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

from torch import Tensor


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
    values, so that it traces into one graph. Optional: ``on_allocation(state, next_state,
    authority, thrust) -> next_state``, called in the same period once the allocation is known
    (``authority (B,)`` in [0, 1], the share of thrust and roll/pitch moment the rotors deliver,
    which the adaptive controller's anti-windup uses; ``thrust (B,)`` N, the collective thrust of
    the allocated rotor speeds, which the measured acceleration uses).
    """

    name: str

    def structure(self) -> tuple:
        """What the law's graph depends on besides tensors (the compiled backend's cache key)."""
        ...

    def plugins(self) -> tuple:
        """Classes and functions whose source the graph is traced from (also in the cache key)."""
        ...

    def parameters(self, dt: float) -> Any:
        """The numbers the law reads, a pytree of tensors (graph inputs, not constants)."""
        ...

    def initial_state(self, seeds: Sequence[int]) -> Any:
        """Per-vehicle state, a pytree of ``(len(seeds), ...)`` tensors."""
        ...

    def log_columns(self) -> tuple[str, ...]:
        """Names of the extra log columns the law returns in ``ControlOutput.extra``."""
        ...

    def law(
        self, x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, xd: Tensor, b1d: Tensor, state: Any, p: Any
    ) -> tuple[ControlOutput, Any]:
        """One evaluation: ``x, v, Omega (B, 3)``, ``R (B, 3, 3)``, ``xd (B, 5, 3)``, ``b1d (B, 3, 3)``
        -> the output and the state of the next period."""
        ...
