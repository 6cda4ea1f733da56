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


def spd_solve(A: Tensor, b: Tensor) -> Tensor:
    """``A^-1 b`` for symmetric positive definite ``A (B, n, n)`` and ``b (B, n, k)``, by Cholesky
    factorisation and two triangular solves written in elementwise ops: ``torch.linalg`` would put an
    op without a C shim into the compiled graph (its native loop calls the artifact without torch's
    proxy executor). ``n`` is small (9 here): the loops unroll when traced. Eager (not compiling),
    ``torch.linalg.solve`` does the same in one call (equal to round-off, ~1e-16 relative)."""
    if not torch.compiler.is_compiling():
        return torch.linalg.solve(A, b)
    n = A.shape[-1]
    L: list[list[Tensor]] = [[] for _ in range(n)]  # L[i][j], j <= i: (B,)
    for j in range(n):
        d = A[:, j, j] - sum((L[j][k] * L[j][k] for k in range(j)), torch.zeros_like(A[:, 0, 0]))
        ljj = torch.sqrt(d)
        for i in range(j, n):
            if i == j:
                L[j].append(ljj)
            else:
                s = A[:, i, j] - sum((L[i][k] * L[j][k] for k in range(j)), torch.zeros_like(A[:, 0, 0]))
                L[i].append(s / ljj)
    y: list[Tensor] = []  # L y = b
    for i in range(n):
        acc = b[:, i] - sum((L[i][k][:, None] * y[k] for k in range(i)), torch.zeros_like(b[:, 0]))
        y.append(acc / L[i][i][:, None])
    x: list[Tensor] = [torch.zeros_like(b[:, 0])] * n  # L^T x = y
    for i in reversed(range(n)):
        acc = y[i] - sum((L[k][i][:, None] * x[k] for k in range(i + 1, n)), torch.zeros_like(b[:, 0]))
        x[i] = acc / L[i][i][:, None]
    return torch.stack(x, 1)
