"""An error-state extended Kalman filter on SO(3) x R^9 with gyro and accelerometer biases.

Nominal state ``x, v, R, b_g, b_a``; error state ``[dx, dv, dtheta, db_g, db_a]`` (15) with the
true attitude ``R = R_hat Exp(dtheta)`` (body-frame error, as Sola's "Quaternion kinematics for
the error-state Kalman filter", 2017, section 6, and PX4's EKF2 in spirit). Per period ``dt``,
from the last period's IMU sample (gyro ``w``, specific force ``s``)::

    w' = w - b_g,  s' = s - b_a,  a = R_hat s' + g e3
    x <- x + v dt + a dt^2 / 2,  v <- v + a dt,  R_hat <- R_hat Exp(w' dt),  b <- phi b
    P <- F P F^T + Q,   F = I + A dt,   A = [[0, I, 0, 0, 0], [0, 0, -R_hat hat(s'), 0, -R_hat],
                                             [0, 0, -hat(w'), -I, 0], [0, 0, 0, -I/tau_g, 0], [0, 0, 0, 0, -I/tau_a]]
    Q = diag(0, sigma_a^2 dt, sigma_g^2 dt, sigma_bg^2 dt, sigma_ba^2 dt)   (the IMU's densities)

A fix ``z = [x, v, h]`` (``h = R^T e1``) that arrives is compared with the estimate of the period
it was sampled in (kept ``L`` periods): residual ``z - [x, v, R_hat^T e1]`` with ``H = [[I, 0, 0,
0, 0], [0, I, 0, 0, 0], [0, 0, hat(R_hat^T e1), 0, 0]]`` (``Exp(-dtheta) h ~ h + h x dtheta``);
the update ``P <- P - K S K^T`` with ``K = P H^T S^-1``, ``S = H P H^T + R``, computed through the
Cholesky factor ``S = L L^T``: ``U = L^-1 H P`` and ``w = L^-1 r`` give ``K S K^T = U^T U`` and the
correction ``K r = U^T w`` (:func:`~quadnn.estimators.common.whiten`; no gain is formed). The
correction is injected and moved to now as in the complementary filter (``dx + L dt dv``); the
covariance is the current one (an approximation for ``L > 0``; without latency the filter is
consistent, tests/test_sensing.py: NEES in the chi-square band). The update runs inside a
``torch.cond`` on whether any vehicle's fix arrived this period (one in five indoors): a vehicle
without one keeps its state in the update as well, so skipping it changes no bit, and a batch's
compiled period costs about half (docs/speed.md, "The update only where a fix arrived").

``F`` and ``H`` are applied by their 3 x 3 blocks (:func:`apply_F`, :func:`apply_H`), never formed:
most of their blocks are zero or identity, so ``F P F^T = F (F P)^T`` costs ~800 multiplications
instead of 6,750 as two dense products. The update costs one 15 x 9 x 15 product and one forward
substitution, where the Joseph form ``(I - K H) P (I - K H)^T + K R K^T`` cost two such products
and a solve with a backward substitution as well (written by blocks; the 9 x 9 solve and the two
products were ~36 % of the compiled period's samples at 1,000 vehicles, docs/speed.md). For the
optimal gain the two forms are the same algebra; tests/test_sensing.py holds this one to the
dense Joseph form to 1e-12. What the Joseph form adds, a covariance that stays positive for any
gain, is not used: the gain is the optimal one, ``U^T U`` is symmetric to the bit, the covariance
is symmetrised after each update, and noise-free fixes every period (variances of 1e-12) keep it
positive (tests/test_sensing.py: every estimator converges to the truth with noise off).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import torch
from torch import Tensor

from quadnn.estimators.common import VAR_FLOOR, delayed, imu_and_fix, push, select, whiten
from quadnn.estimators.protocol import ESTIMATORS, Estimate
from quadnn.ranges import check_fields, num
from quadnn.sensors.imu import ImuAxis
from quadnn.sensors.protocol import Sensor, Truth
from quadnn.so3 import hat, matmul, matvec, rotvec_to_rotmat

N = 15


@dataclass(frozen=True)
class EkfOptions:
    """The initial uncertainty (the filter starts on the truth, biases at zero)."""

    sigma_x0: float = num(0.01, gt=0, le=100.0)  # m
    sigma_v0: float = num(0.01, gt=0, le=100.0)  # m/s
    sigma_theta0: float = num(0.01, gt=0, le=3.0)  # rad
    #: rad/s and m/s^2; null: the IMU's turn-on bias sigma (floored at 1e-4: a bias it may learn)
    sigma_bg0: float | None = None
    sigma_ba0: float | None = None


class EkfParams(NamedTuple):
    dt: Tensor
    g: Tensor
    Q: Tensor  # (15,) per-period process noise variances
    phi: Tensor  # (15,) the bias decay per period on the bias entries, 1 elsewhere (only 9: are used)
    Rm: Tensor  # (9,) fix variances [x, v, h]
    P0: Tensor  # (15,) initial variances
    lag: Tensor  # s, the fix's latency


class EkfState(NamedTuple):
    started: Tensor  # (B, 1)
    x: Tensor
    v: Tensor
    R: Tensor
    bg: Tensor
    ba: Tensor
    P: Tensor  # (B, 15, 15)
    imu: Tensor  # (B, 6), last period's sample
    history: Tensor  # (B, L, 9): [x, v, R_hat^T e1] of the last L periods


def _phi(axis: ImuAxis, dt: float) -> float:
    tau = axis.bias_correlation_time
    return 1.0 if math.isinf(tau) else math.exp(-dt / tau)


@ESTIMATORS.register("ekf")
class ErrorStateEkf:
    """See the module docstring; needs the sensors ``imu`` and ``fix``."""

    Options = EkfOptions
    name = "ekf"
    covariance = True  # whether Estimate.P holds the error covariance (the nees column)
    needs = ("imu", "fix")

    def __init__(self, options: EkfOptions, sensors: Sequence[Sensor], dt: float, g: float = 9.81) -> None:
        check_fields(options, "estimator.options", skip_none=True)
        self.imu, self.fix = imu_and_fix(self.name, sensors)
        self.options, self.dt, self.g = options, dt, g

    def parameters(self) -> EkfParams:
        o, ip, fp, dt = self.options, self.imu.params, self.fix.params, self.dt
        gy, ac = ip.gyro, ip.accel
        q = [0.0] * 3 + [ac.noise_density**2 * dt] * 3 + [gy.noise_density**2 * dt] * 3
        q += [gy.random_walk**2 * dt] * 3 + [ac.random_walk**2 * dt] * 3
        phi = [1.0] * 9 + [_phi(gy, dt)] * 3 + [_phi(ac, dt)] * 3
        rm = [fp.position_sigma**2] * 3 + [fp.velocity_sigma**2] * 3 + [fp.heading_sigma**2] * 3
        sbg = o.sigma_bg0 if o.sigma_bg0 is not None else max(gy.turn_on_bias_sigma, 1e-4)
        sba = o.sigma_ba0 if o.sigma_ba0 is not None else max(ac.turn_on_bias_sigma, 1e-4)
        p0 = [o.sigma_x0**2] * 3 + [o.sigma_v0**2] * 3 + [o.sigma_theta0**2] * 3 + [sbg**2] * 3 + [sba**2] * 3
        T = lambda x: torch.tensor(x, dtype=torch.float64)  # noqa: E731
        return EkfParams(T(dt), T(self.g), T(q), T(phi), T([r + VAR_FLOOR for r in rm]), T(p0), T(self.fix.delay * dt))

    def initial_state(self, batch: int) -> EkfState:
        z = torch.zeros(batch, 3, dtype=torch.float64)
        eye = torch.eye(3, dtype=torch.float64).expand(batch, 3, 3).contiguous()
        return EkfState(torch.zeros(batch, 1, dtype=torch.float64), z, z.clone(), eye, z.clone(), z.clone(),
                        torch.zeros(batch, N, N, dtype=torch.float64), torch.zeros(batch, 6, dtype=torch.float64),
                        torch.zeros(batch, self.fix.delay, 9, dtype=torch.float64))  # fmt: skip

    def estimate(self, z: dict[str, Tensor], truth: Truth, s: EkfState, p: EkfParams) -> tuple[Estimate, EkfState]:
        imu, fix = z["imu"], z["fix"]
        B, run = imu.shape[0], s.started
        # period 0: start on the truth; then propagate with the last period's sample and correct
        x, v, R = select(run, s.x, truth.x), select(run, s.v, truth.v), select(run, s.R, truth.R)
        P = select(run, s.P, torch.diag_embed(p.P0).expand(B, N, N))
        x, v, R, bg, ba, P = _propagate(s, x, v, R, P, p)
        # the update only in a period where some vehicle's fix arrived (one in five indoors): a vehicle
        # without one keeps its state either way, so skipping it for all changes no bit (docs/speed.md);
        # the operator, not torch.cond, which in eager runs under dynamo; exported, a branch in the graph
        fresh = fix[:, 9:10] * (fix[:, 6:9].abs().sum(-1, keepdim=True) > 0)  # (a fix holds a heading)
        x, v, R, bg, ba, P, d = torch.ops.higher_order.cond(
            (fresh > 0).any(), _correct, _keep, (s.history, fix, fresh, x, v, R, bg, ba, P, p.Rm, p.lag)
        )
        dx, dv = d[:, 0:3], d[:, 3:6]
        L = s.history.shape[1]
        age = torch.arange(L, dtype=x.dtype)[None, :, None] * p.dt  # the kept estimates' times after the sample
        zero = torch.zeros(B, L, 3, dtype=x.dtype)
        corr = torch.cat([dx[:, None] + age * dv[:, None], dv[:, None].expand(-1, L, 3), zero], -1)
        history = push(s.history + corr, torch.cat([x, v, R[..., 0, :]], -1))
        nxt = EkfState(torch.ones_like(run), x, v, R, bg, ba, P, imu.clone(), history)  # (a copy: a sensor state too)
        a_now = matvec(R, imu[:, 3:] - ba)
        a_now = torch.cat([a_now[:, :2], a_now[:, 2:] + p.g], -1)
        return Estimate(x, v, R, imu[:, :3] - bg, a_now, bg, ba, P), nxt


def apply_F(X: Tensor, R: Tensor, sf: Tensor, w: Tensor, dt: Tensor, phi: Tensor) -> Tensor:
    """``F X`` for ``X (B, 15, k)`` by blocks: ``F = I + A dt`` of the module docstring on the
    navigation rows, ``phi`` (the bias decay, exact) on the bias rows; ``sf``, ``w``: the
    bias-corrected specific force and rate, ``(B, 3)``."""
    X0, X1, X2, X3, X4 = (X[:, i : i + 3] for i in range(0, N, 3))  # (slices: batch-last has rules for them)
    return torch.cat([
        X0 + dt * X1,
        X1 - dt * matmul(R, matmul(hat(sf), X2) + X4),  # A_12 = -R hat(s'), A_14 = -R
        X2 - dt * (matmul(hat(w), X2) + X3),  # A_22 = -hat(w'), A_23 = -I
        phi[9:12, None] * X3,
        phi[12:15, None] * X4,
    ], 1)  # fmt: skip


def apply_H(X: Tensor, h_hat: Tensor) -> Tensor:
    """``H X`` for ``X (B, 15, k)``, ``H`` of the module docstring by blocks: ``(B, 9, k)``."""
    return torch.cat([X[:, 0:6], matmul(hat(h_hat), X[:, 6:9])], 1)


def _propagate(
    s: EkfState, x: Tensor, v: Tensor, R: Tensor, P: Tensor, p: EkfParams
) -> tuple[Tensor, Tensor, Tensor, Tensor, Tensor, Tensor]:
    """The nominal state and the covariance one period on, from the last period's IMU sample (none
    in period 0: ``s.started`` is 0 there)."""
    run, dt = s.started, p.dt
    w, sf = s.imu[:, :3] - s.bg, s.imu[:, 3:] - s.ba
    a = matvec(R, sf)
    a = torch.cat([a[:, :2], a[:, 2:] + p.g], -1)
    FP = apply_F(P, R, sf, w, dt, p.phi)
    FPFt = apply_F(FP.transpose(-1, -2), R, sf, w, dt, p.phi)  # F (F P)^T = F P F^T (P symmetric)
    P = torch.where(run[..., None] > 0, FPFt + torch.diag(p.Q), P)
    x = x + run * (v * dt + 0.5 * a * dt * dt)
    v = v + run * a * dt
    R = matmul(R, rotvec_to_rotmat(run * w * dt))
    bg = s.bg * torch.where(run > 0, p.phi[9:12], torch.ones_like(p.phi[9:12]))
    ba = s.ba * torch.where(run > 0, p.phi[12:15], torch.ones_like(p.phi[12:15]))
    return x, v, R, bg, ba, P


def _keep(*operands: Tensor) -> tuple[Tensor, ...]:
    """:func:`_correct` when no vehicle's fix arrived (the same operands): the state ``x, v, R, b_g,
    b_a, P`` as it is (copies: a branch's outputs may not alias its inputs) and no correction."""
    x, v, R, bg, ba, P = operands[3:9]
    return x.clone(), v.clone(), R.clone(), bg.clone(), ba.clone(), P.clone(), torch.zeros_like(P[:, 0])


def _correct(
    history: Tensor,
    fix: Tensor,
    fresh: Tensor,
    x: Tensor,
    v: Tensor,
    R: Tensor,
    bg: Tensor,
    ba: Tensor,
    P: Tensor,
    Rm: Tensor,
    lag: Tensor,
) -> tuple[Tensor, Tensor, Tensor, Tensor, Tensor, Tensor, Tensor]:
    """The update by a fix that arrived (``fix (B, 10)``; ``fresh (B, 1)``: whether it did), against the
    estimate of when it was sampled (``history``); also returns the injected correction ``d (B, 15)``.
    ``Rm``, ``lag``: :class:`EkfParams`' (a branch of a cond takes tensors only)."""
    then = delayed(history, torch.cat([x, v, R[..., 0, :]], -1))  # R_hat^T e1 is the first row of R_hat
    h_hat = then[:, 6:9]
    h = fix[:, 6:9] / torch.linalg.vector_norm(fix[:, 6:9], dim=-1, keepdim=True).clamp_min(1e-9)
    r = torch.cat([fix[:, 0:6] - then[:, 0:6], h - h_hat], -1)  # (B, 9)
    HP = apply_H(P, h_hat)  # (B, 9, 15)
    S = apply_H(HP.transpose(-1, -2), h_hat) + torch.diag(Rm)  # H (H P)^T = H P H^T
    # S = L L^T: U = L^-1 H P, w = L^-1 r; then K r = P H^T S^-1 r = U^T w and K H P = U^T U
    Uw = whiten(S, torch.cat([HP, r[..., None]], -1))  # (B, 9, 16)
    U = Uw[..., :N]
    P_new = P - matmul(U.transpose(-1, -2), U)  # P - K S K^T, symmetric where P is
    P = select(fresh, 0.5 * (P_new + P_new.transpose(-1, -2)), P)
    d = fresh * matvec(U.transpose(-1, -2), Uw[..., N])
    x = x + d[:, 0:3] + lag * d[:, 3:6]
    v = v + d[:, 3:6]
    R = matmul(R, rotvec_to_rotmat(d[:, 6:9]))
    return x, v, R, bg + d[:, 9:12], ba + d[:, 12:15], P, d
