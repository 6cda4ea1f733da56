"""Pieces the filters share: reading their sensors, starting on the truth, the fix's latency."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import Tensor

from quadnn.ranges import ConfigError
from quadnn.sensors.fix import FixSensor
from quadnn.sensors.imu import ImuSensor
from quadnn.sensors.protocol import Sensor

#: the floor under a measurement variance (m^2, (m/s)^2, rad^2): noise-free fixes keep the
#: innovation covariance invertible
VAR_FLOOR = 1e-12


def imu_and_fix(name: str, sensors: Sequence[Sensor]) -> tuple[ImuSensor, FixSensor]:
    """The IMU and the fix an estimator reads; ConfigError naming ``estimator.name`` without them."""
    by = {s.name: s for s in sensors}
    missing = [n for n in ("imu", "fix") if n not in by]
    if missing:
        raise ConfigError(
            f"estimator.name = {name!r} needs the sensors {missing} (sensors.{missing[0]} is null; "
            f"the config has {sorted(by) or 'none'}): choose sensors=indoor or outdoor, or estimator=truth"
        )
    imu, fix = by["imu"], by["fix"]
    if not isinstance(imu, ImuSensor) or not isinstance(fix, FixSensor):
        raise ConfigError(f"estimator.name = {name!r}: sensors 'imu' and 'fix' must be the built-in kinds")
    return imu, fix


def select(flag: Tensor, a: Tensor, b: Tensor) -> Tensor:
    """``a`` for the vehicles whose ``flag (B, 1)`` is > 0 (the filter has started, a fix arrived), else
    ``b``, for tensors ``(B, ...)`` of any rank."""
    f = flag.reshape(flag.shape[0], *([1] * (a.dim() - 1)))
    return torch.where(f > 0, a, b)


def push(history: Tensor, now: Tensor) -> Tensor:
    """The last ``L`` periods' values ``(B, L, n)``, oldest first, with ``now (B, n)`` appended."""
    if history.shape[1] == 0:
        return history
    return torch.cat([history[:, 1:], now[:, None]], 1)


def delayed(history: Tensor, now: Tensor) -> Tensor:
    """The value ``L`` periods ago (the oldest in ``history``), or ``now`` without latency."""
    return history[:, 0] if history.shape[1] else now


def _cholesky(A: Tensor) -> list[list[Tensor]]:
    """The lower factor of ``A = L L^T``, element by element: ``L[i][j] (B,)`` for ``j <= i``."""
    n = A.shape[-1]
    L: list[list[Tensor]] = [[] for _ in range(n)]
    for j in range(n):
        d = A[:, j, j] - sum((L[j][k] * L[j][k] for k in range(j)), torch.zeros_like(A[:, 0, 0]))
        ljj = torch.sqrt(d)
        for i in range(j, n):
            if i == j:
                L[j].append(ljj)
            else:
                s = A[:, i, j] - sum((L[i][k] * L[j][k] for k in range(j)), torch.zeros_like(A[:, 0, 0]))
                L[i].append(s / ljj)
    return L


def _forward(L: list[list[Tensor]], b: Tensor) -> list[Tensor]:
    """``y = L^-1 b`` by forward substitution, row by row: ``y[i] (B, k)``."""
    y: list[Tensor] = []
    for i in range(len(L)):
        acc = b[:, i] - sum((L[i][k][:, None] * y[k] for k in range(i)), torch.zeros_like(b[:, 0]))
        y.append(acc / L[i][i][:, None])
    return y


def whiten(A: Tensor, b: Tensor) -> Tensor:
    """``L^-1 b`` for symmetric positive definite ``A = L L^T (B, n, n)`` (Cholesky) and ``b (B, n, k)``:
    then ``b^T A^-1 c = (L^-1 b)^T (L^-1 c)``: the EKF's update and the NEES need only such
    products, so no backward substitution. Traced (compiling), written in elementwise ops:
    ``torch.linalg`` would put an op without a C shim into the compiled graph (its native loop
    calls the artifact without torch's proxy executor); ``n`` is small (9 here), and the loops
    unroll. Eager, ``torch.linalg.cholesky`` and ``solve_triangular`` (equal to round-off, tested)."""
    if not torch.compiler.is_compiling():
        return torch.linalg.solve_triangular(torch.linalg.cholesky(A), b, upper=False)
    return torch.stack(_forward(_cholesky(A), b), 1)
