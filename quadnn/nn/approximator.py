"""The adaptive-approximator protocol and the architecture registry.

An approximator estimates one disturbance, ``Delta_bar = f(x_nn; state)``, and adapts its own
state (its weights) by projection-bounded laws driven by the error signal ``a`` (eq. a1a2).
Everything it exchanges with the controller is a pytree of tensors (:mod:`quadnn.tree`), so a
new architecture may keep state of any shape: the controller, both backends and the log take
it as it comes. Weight-norm log columns come from :meth:`Approximator.weight_norms`.

To add an architecture: one module with a parameter dataclass (its config keys, with a
``validate(prefix)`` method and an ``architecture`` field) and a class implementing
:class:`Approximator`, registered with ``@register("name")``; then one config file
``conf/network/<name>.yaml`` (or ``network.position.architecture=name``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

import torch
from torch import Tensor

from quadnn.registry import ARCHITECTURES as ARCHITECTURES  # name -> class with .Params; (params, n_in, n_out)
from quadnn.tree import PyTree

register = ARCHITECTURES.register


@runtime_checkable
class ApproximatorParams(Protocol):
    """What the controller and the stability check read from any architecture's parameter
    dataclass (each architecture adds its own keys): its registry name, its input's registry
    name (:mod:`quadnn.nn.features`) and ``c``, the ``c1`` or ``c2`` of its error signal (eq. a1a2)."""

    @property
    def architecture(self) -> str: ...

    @property
    def features(self) -> str: ...

    @property
    def c(self) -> float: ...

    def validate(self, prefix: str) -> None:
        """Raise :class:`quadnn.ranges.ConfigError` naming ``prefix.<key>`` for a value out of range."""
        ...


@runtime_checkable
class Approximator(Protocol):
    """One adaptive network; shapes for a batch ``*b`` of vehicles.

    ``x_nn (*b, n_in + 1)`` (a leading 1, then the features), ``a (*b, n_out)``; ``state`` and
    the rates are pytrees of ``(*b, ...)`` tensors of the same structure; ``gains`` a pytree of
    0-d tensors (graph inputs of the compiled backend, so a gain sweep reuses one artifact).
    """

    n_in: int
    n_out: int

    def structure(self) -> tuple:
        """What the computation graph depends on besides tensors (widths, activations...)."""
        ...

    def plugins(self) -> tuple:
        """Classes/functions whose source the graph is traced from (compiled cache key)."""
        ...

    def gains(self) -> PyTree:
        """The law's numbers as a pytree of tensors (adaptation gains, bounds)."""
        ...

    def initial_state(self, generators: Sequence[torch.Generator]) -> PyTree:
        """Seeded initial state, one generator per vehicle: batch shape ``(len(generators),)``."""
        ...

    def forward(self, x_nn: Tensor, state: PyTree) -> tuple[Tensor, PyTree]:
        """``Delta_bar (*b, n_out)`` and whatever the rates need from the forward pass."""
        ...

    def rates(self, x_nn: Tensor, a: Tensor, cache: PyTree, state: PyTree, gains: PyTree) -> PyTree:
        """Projected adaptive-law rates: a pytree like ``state``, or one in the architecture's own
        form with an ``as_state()`` method that gives that pytree (:func:`rate_tensors`)."""
        ...

    def estimate_rate(self, x_nn: Tensor, dx_nn: Tensor, cache: PyTree, state: PyTree, rates: PyTree) -> Tensor:
        """``d Delta_bar / dt (*b, n_out)`` from the input's rate ``dx_nn`` and the weights' ``rates``."""
        ...

    def step(self, state: PyTree, rates: PyTree, dt: Tensor, gains: PyTree) -> PyTree:
        """The state one period ``dt`` later, inside its bounds."""
        ...

    def weight_norms(self, state: PyTree) -> dict[str, Tensor]:
        """Name -> ``(*b,)`` norm, one per adapted weight (log columns ``norm_<name><i>``)."""
        ...


def make_approximator(params: ApproximatorParams, n_in: int, n_out: int) -> Approximator:
    """The registered architecture ``params.architecture`` for ``n_in`` features and ``n_out`` outputs."""
    return ARCHITECTURES[params.architecture](params, n_in, n_out)


def rate_tensors(rates: PyTree) -> PyTree:
    """The rates of :meth:`Approximator.rates` as a pytree like the state (the MLP's are factored)."""
    return rates.as_state() if hasattr(rates, "as_state") else rates


def frobenius(Z: Tensor) -> Tensor:
    """Frobenius norm over the last two axes, ``(*b, r, c) -> (*b,)``."""
    return (Z * Z).sum((-1, -2)).sqrt()


def norm_column(weight: str, network: str) -> str:
    """The log column of a weight's norm: ``norm_W1`` (weight ``W`` of network 1), or with a
    separator after a layer number, ``norm_V2_1`` (layer ``V2`` of network 1)."""
    return f"norm_{weight}_{network}" if weight[-1:].isdigit() else f"norm_{weight}{network}"
