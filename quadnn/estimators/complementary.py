"""The complementary filter: attitude by Mahony, Hamel & Pflimlin's explicit complementary filter
on SO(3) with gyro-bias estimation (IEEE TAC 53(5), 2008, eqs. 32-33), position and velocity by
a Kalman filter driven by the rotated accelerometer and corrected by the fixes.

Attitude, per period ``dt``, from the last period's IMU sample (gyro ``w``, specific force ``s``)
and the heading vector of the last fix ``h`` (``R^T e1``, :mod:`quadnn.sensors.fix`)::

    w_mes = k_a (v_a x R_hat^T e3) + k_h (v_h x R_hat^T e1),   v_a = -s/|s|, v_h = h/|h|
    R_hat <- R_hat Exp((w - b_hat + k_P w_mes) dt),            b_hat <- b_hat - k_I w_mes dt

Linearised at hover the roll/pitch error obeys ``d' = -k d + n_g + k n_a / g`` with ``k = k_P k_a``
(yaw: ``k_P k_h``), so with white noise alone its stationary variance per axis is
``sigma_g^2 / (2 k) + k sigma_a^2 / (2 g^2)`` (densities; tests/test_sensing.py holds the
filter to it). The accelerometer is taken as gravity: under acceleration ``a`` the reference tilts
by ``|a_horizontal|/g``, low-passed by ``1/k`` (the defaults, ``k`` = 0.5/s, average a
figure-eight's accelerations; in flight the EKF is the estimator to fly).

Position and velocity: per axis a two-state Kalman filter ``[p, v]`` with input ``a = R_hat s + g
e3`` (process noise the accelerometer's density) and measurements the fix's position and
velocity. A fix sampled ``L`` periods ago is compared with the estimate of then (kept ``L``
periods), and the correction ``(dp, dv)`` moved to now through the kinematics (``dp + L dt dv``);
the kept estimates are corrected alike, so the next fix is not counted twice.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import torch
from torch import Tensor

from quadnn.estimators.common import VAR_FLOOR, delayed, imu_and_fix, push, select
from quadnn.estimators.protocol import ESTIMATORS, Estimate
from quadnn.ranges import check_fields, num
from quadnn.sensors.protocol import Sensor, Truth
from quadnn.so3 import matmul, matvec, rotvec_to_rotmat


@dataclass(frozen=True)
class ComplementaryOptions:
    """Gains of the attitude filter (Mahony 2008's k_P, k_I and the vector weights k_i)."""

    k_P: float = num(1.0, gt=0, le=100.0)  # 1/s, proportional gain
    k_I: float = num(0.05, ge=0, le=100.0)  # 1/s^2 per unit weight, gyro-bias integral gain
    k_a: float = num(0.5, ge=0, le=10.0)  # weight of the accelerometer's gravity direction
    k_h: float = num(0.5, ge=0, le=10.0)  # weight of the fix's heading vector


class ComplementaryParams(NamedTuple):
    dt: Tensor
    g: Tensor
    k_P: Tensor
    k_I: Tensor
    k_a: Tensor
    k_h: Tensor
    q: Tensor  # (m/s^2)^2/Hz, accelerometer white-noise density squared (process noise)
    r_x: Tensor  # m^2, fix position variance
    r_v: Tensor  # (m/s)^2, fix velocity variance
    lag: Tensor  # s, the fix's latency (L dt)


class ComplementaryState(NamedTuple):
    started: Tensor  # (B, 1)
    R: Tensor  # (B, 3, 3)
    b: Tensor  # (B, 3) rad/s, gyro bias estimate
    x: Tensor  # (B, 3)
    v: Tensor  # (B, 3)
    P: Tensor  # (B, 2, 2), the per-axis [p, v] covariance (the same on every axis)
    imu: Tensor  # (B, 6), last period's IMU sample
    history: Tensor  # (B, L, 6): [x, v] of the last L periods, oldest first


@ESTIMATORS.register("complementary")
class ComplementaryFilter:
    """See the module docstring; needs the sensors ``imu`` and ``fix``."""

    Options = ComplementaryOptions
    name = "complementary"
    covariance = False  # whether Estimate.P holds the error covariance (the nees column)
    needs = ("imu", "fix")

    def __init__(self, options: ComplementaryOptions, sensors: Sequence[Sensor], dt: float, g: float = 9.81) -> None:
        check_fields(options, "estimator.options")
        self.imu, self.fix = imu_and_fix(self.name, sensors)
        self.options, self.dt, self.g = options, dt, g

    def parameters(self) -> ComplementaryParams:
        o, fp, ip = self.options, self.fix.params, self.imu.params
        T = lambda x: torch.tensor(float(x), dtype=torch.float64)  # noqa: E731
        return ComplementaryParams(
            T(self.dt), T(self.g), T(o.k_P), T(o.k_I), T(o.k_a), T(o.k_h), T(ip.accel.noise_density**2 + VAR_FLOOR),
            T(fp.position_sigma**2 + VAR_FLOOR), T(fp.velocity_sigma**2 + VAR_FLOOR), T(self.fix.delay * self.dt),
        )  # fmt: skip

    def initial_state(self, batch: int) -> ComplementaryState:
        z = torch.zeros(batch, 3, dtype=torch.float64)
        eye = torch.eye(3, dtype=torch.float64).expand(batch, 3, 3).contiguous()
        P = torch.diag(torch.tensor([1e-4, 1e-4], dtype=torch.float64)).expand(batch, 2, 2).contiguous()
        hist = torch.zeros(batch, self.fix.delay, 6, dtype=torch.float64)
        return ComplementaryState(torch.zeros(batch, 1, dtype=torch.float64), eye, z, z.clone(), z.clone(), P,
                                  torch.zeros(batch, 6, dtype=torch.float64), hist)  # fmt: skip

    def estimate(
        self, z: dict[str, Tensor], truth: Truth, s: ComplementaryState, p: ComplementaryParams
    ) -> tuple[Estimate, ComplementaryState]:
        imu, fix = z["imu"], z["fix"]
        # period 0: start on the truth, bias zero, and propagate nothing (no previous sample)
        R = select(s.started, s.R, truth.R)
        x, v = select(s.started, s.x, truth.x), select(s.started, s.v, truth.v)
        run = s.started  # (B, 1): 1 from period 1 on
        w, sf = s.imu[:, :3], s.imu[:, 3:]
        # attitude: Mahony's explicit complementary filter with the last period's sample
        va = -sf / torch.linalg.vector_norm(sf, dim=-1, keepdim=True).clamp_min(1e-9)
        h = fix[:, 6:9]
        vh = h / torch.linalg.vector_norm(h, dim=-1, keepdim=True).clamp_min(1e-9)
        RT = R.transpose(-1, -2)
        w_mes = p.k_a * torch.linalg.cross(va, RT[..., 2]) + p.k_h * torch.linalg.cross(vh, RT[..., 0])
        R = matmul(R, rotvec_to_rotmat(run * (w - s.b + p.k_P * w_mes) * p.dt))
        b = s.b - run * p.k_I * w_mes * p.dt
        # position and velocity: predict with the rotated accelerometer ...
        a = matvec(s.R, sf)
        a = torch.cat([a[:, :2], a[:, 2:] + p.g], -1)
        dt = p.dt
        x = x + run * (v * dt + 0.5 * a * dt * dt)
        v = v + run * a * dt
        F = torch.stack([torch.ones_like(dt), dt, torch.zeros_like(dt), torch.ones_like(dt)]).reshape(2, 2)
        Q = p.q * torch.stack([dt**3 / 3, dt**2 / 2, dt**2 / 2, dt]).reshape(2, 2)
        P = torch.where(run[..., None] > 0, matmul(matmul(F, s.P), F.T) + Q, s.P)
        # ... and correct with a fix that arrived, against the estimate of when it was sampled
        then = delayed(s.history, torch.cat([x, v], -1))
        nu_x, nu_v = fix[:, 0:3] - then[:, :3], fix[:, 3:6] - then[:, 3:]
        S = P + torch.diag(torch.stack([p.r_x, p.r_v]))
        # (B, 2, 2); H = I on each axis. S^-1 in closed form (no linalg op: its error checks are a side
        # effect the compiled graph would have to carry)
        det = S[:, 0, 0] * S[:, 1, 1] - S[:, 0, 1] * S[:, 1, 0]
        S_inv = (
            torch.stack([S[:, 1, 1], -S[:, 0, 1], -S[:, 1, 0], S[:, 0, 0]], -1).reshape(-1, 2, 2) / det[:, None, None]
        )
        K = matmul(P, S_inv)
        dx = K[:, 0, 0, None] * nu_x + K[:, 0, 1, None] * nu_v
        dv = K[:, 1, 0, None] * nu_x + K[:, 1, 1, None] * nu_v
        fresh = fix[:, 9:10]
        I_K = torch.eye(2, dtype=P.dtype) - K
        KT = K.transpose(-1, -2)
        P_new = matmul(matmul(I_K, P), I_K.transpose(-1, -2)) + matmul(K * torch.stack([p.r_x, p.r_v]), KT)
        P = select(fresh, P_new, P)
        x = x + fresh * (dx + p.lag * dv)
        v = v + fresh * dv
        L = s.history.shape[1]
        age = torch.arange(L, dtype=x.dtype)[None, :, None] * dt  # the kept estimates' times after the sample
        fix_hist = torch.cat([dx[:, None] + age * dv[:, None], dv[:, None].expand(-1, L, 3)], -1)
        history = push(s.history + fresh[:, None] * fix_hist, torch.cat([x, v], -1))
        one = torch.ones_like(s.started)
        nxt = ComplementaryState(one, R, b, x, v, P, imu.clone(), history)  # (own buffer: a sensor state too)
        a_now = matvec(R, imu[:, 3:])
        a_now = torch.cat([a_now[:, :2], a_now[:, 2:] + p.g], -1)
        zero = torch.zeros_like(b)
        return Estimate(x, v, R, imu[:, :3] - b, a_now, b, zero, P.new_zeros(P.shape[0], 0, 0)), nxt
