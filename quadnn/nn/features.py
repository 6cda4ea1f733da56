"""Network inputs ``x_nn = [1, x_1, x_2]`` (eqs. x12_1, x12_2), by registry name.

A feature map takes the vehicle state and the control errors and returns ``(*b, N1 + 1)``.
"""

from __future__ import annotations

from collections.abc import Callable

import torch
from torch import Tensor

from quadnn.registry import FEATURES as FEATURES
from quadnn.so3 import rotmat_to_euler

FeatureFn = Callable[..., Tensor]
#: name -> ``rate(x, v, R, Omega, dv, xd) -> d x_nn / dt``, for the features whose time derivative
#: is known (position features: it enters ``dDelta1_bar/dt``); others count as constant
FEATURE_RATES: dict[str, FeatureFn] = {}


def register(
    name: str, n_in: int, rate: FeatureFn | None = None, replace: bool = False
) -> Callable[[FeatureFn], FeatureFn]:
    """Register a feature map ``(x, v, R, Omega, ex, ev, eR, eOmega) -> (*b, n_in + 1)``, and optionally
    its time derivative ``rate(x, v, R, Omega, dv, xd) -> (*b, n_in + 1)``; a name that is taken is
    refused unless ``replace=True`` (:class:`quadnn.registry.Registry`)."""

    def deco(fn: FeatureFn) -> FeatureFn:
        FEATURES.add(name, (n_in, fn), replace=replace)
        if rate is not None:
            FEATURE_RATES[name] = rate
        elif replace:
            FEATURE_RATES.pop(name, None)
        return fn

    return deco


def _state_rate(x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, dv: Tensor, xd: Tensor) -> Tensor:
    """``d/dt [1, x, v] = [0, v, dv]``, ``dv`` the model acceleration."""
    return torch.cat([torch.zeros_like(x[..., :1]), v, dv], dim=-1)


def _errors_rate(x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, dv: Tensor, xd: Tensor) -> Tensor:
    """``d/dt [1, e_x, e_v] = [0, e_v, dv - a_d]`` with ``a_d`` the desired acceleration (the features
    read the previous period's errors: the rate of the current ones is the same to first order)."""
    return torch.cat([torch.zeros_like(x[..., :1]), v - xd[..., 1, :], dv - xd[..., 2, :]], dim=-1)


def _one(x: Tensor) -> Tensor:
    return torch.ones_like(x[..., :1])


@register("state", 6, rate=_state_rate)
def state(x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, ex: Tensor, ev: Tensor, eR: Tensor, eOmega: Tensor) -> Tensor:
    """Position network of the paper: ``[1, x, v]``."""
    return torch.cat([_one(x), x, v], dim=-1)


@register("errors", 6, rate=_errors_rate)
def errors(
    x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, ex: Tensor, ev: Tensor, eR: Tensor, eOmega: Tensor
) -> Tensor:
    """``[1, e_x, e_v]``: trajectory-independent position input."""
    return torch.cat([_one(x), ex, ev], dim=-1)


@register("euler", 6)
def euler(x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, ex: Tensor, ev: Tensor, eR: Tensor, eOmega: Tensor) -> Tensor:
    """Attitude network of the paper: ``[1, E(R), Omega]``, singular at pitch +-90 deg."""
    return torch.cat([_one(x), rotmat_to_euler(R), Omega], dim=-1)


@register("rotmat", 12)
def rotmat(
    x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, ex: Tensor, ev: Tensor, eR: Tensor, eOmega: Tensor
) -> Tensor:
    """``[1, vec(R), Omega]``: no Euler-angle singularity."""
    return torch.cat([_one(x), R.flatten(-2), Omega], dim=-1)


@register("attitude_errors", 6)
def attitude_errors(
    x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, ex: Tensor, ev: Tensor, eR: Tensor, eOmega: Tensor
) -> Tensor:
    """``[1, e_R, e_Omega]``."""
    return torch.cat([_one(x), eR, eOmega], dim=-1)
