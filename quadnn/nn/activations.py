"""Activation functions ``s`` and their derivatives ``s'``, by registry name.

Each is elementwise on ``(*b, N2)``. The paper uses the sigmoid; its bounds ``|s| <= 1`` and
``|s'| <= 1/4`` enter the proof, and every bounded choice here keeps ``|s|, |s'| <= 1``.
To add one: subclass :class:`Activation`, decorate with ``@register("name")``.
"""

from __future__ import annotations

import torch
from torch import Tensor

from quadnn.registry import ACTIVATIONS as ACTIVATIONS

register = ACTIVATIONS.register


class Activation:
    def __call__(self, z: Tensor) -> tuple[Tensor, Tensor]:
        """``z -> (s(z), s'(z))``, computed together to share work."""
        raise NotImplementedError


@register("sigmoid")
class Sigmoid(Activation):
    def __call__(self, z: Tensor) -> tuple[Tensor, Tensor]:
        s = torch.sigmoid(z)
        return s, s * (1 - s)


@register("tanh")
class Tanh(Activation):
    def __call__(self, z: Tensor) -> tuple[Tensor, Tensor]:
        s = torch.tanh(z)
        return s, 1 - s * s


@register("gaussian")
class Gaussian(Activation):
    """Gaussian radial basis ``exp(-z^2 / 2)`` of the pre-activation ``z = V^T x_nn``."""

    def __call__(self, z: Tensor) -> tuple[Tensor, Tensor]:
        s = torch.exp(-0.5 * z * z)
        return s, -z * s


@register("softsign")
class Softsign(Activation):
    def __call__(self, z: Tensor) -> tuple[Tensor, Tensor]:
        d = 1 / (1 + z.abs())
        return z * d, d * d


@register("silu")
class SiLU(Activation):
    """``z sigmoid(z)``: unbounded, so outside the paper's proof; offered for comparison."""

    def __call__(self, z: Tensor) -> tuple[Tensor, Tensor]:
        sg = torch.sigmoid(z)
        return z * sg, sg * (1 + z * (1 - sg))


def make_activation(name: str) -> Activation:
    return ACTIVATIONS[name]()
