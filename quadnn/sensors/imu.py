"""An inertial measurement unit: gyroscope and accelerometer with white noise, bias instability
and turn-on bias, in the continuous-time convention of Kalibr and PX4's Gazebo IMU plugin.

Per axis, with sample period ``dt``:

- white noise of density ``sigma_n`` (unit/sqrt(Hz)): a discrete standard deviation
  ``sigma_n / sqrt(dt)`` per sample;
- the bias: a first-order Gauss-Markov process ``b' = -b / tau_b + sigma_b w`` (``sigma_b`` the
  random-walk density, unit/s/sqrt(Hz)), discretised exactly: ``b_{k+1} = phi b_k + sigma_b
  sqrt(tau_b (1 - phi^2) / 2) w_k`` with ``phi = exp(-dt / tau_b)``; ``tau_b = inf`` is Kalibr's pure
  random walk, ``b_{k+1} = b_k + sigma_b sqrt(dt) w_k``;
- a turn-on bias drawn once, ``N(0, sigma_0^2)``.

The gyroscope measures the body rate ``Omega``; the accelerometer the specific force at the IMU's
position ``r`` (body frame, from the centre of mass): ``R^T (a - g e3) + dOmega x r + Omega x
(Omega x r)`` with ``a`` the inertial acceleration (e3 down, docs/model.md section 1). Noise comes
from one ``numpy.random.Generator`` per vehicle, so a vehicle measures the same in a batch as alone.

Defaults (:data:`ADIS16448`): PX4's Gazebo IMU plugin (``gazebo_imu_plugin``), whose values are
the Analog Devices ADIS16448's datasheet figures in this convention (docs/model.md section 8).
"""

from __future__ import annotations

import ctypes
import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import torch
from torch import Tensor

from quadnn.compiled import clib
from quadnn.ranges import check_fields, num
from quadnn.sensors.protocol import SENSORS, Truth, sample_periods
from quadnn.so3 import matvec


@dataclass  # (not frozen: Hydra merges a preset into a null node of this type field by field)
class ImuAxis:
    """One sensor's noise (the same on its three axes), in its own unit ``u`` (rad/s or m/s^2)."""

    noise_density: float = num(0.0, ge=0)  # u/sqrt(Hz), white noise
    random_walk: float = num(0.0, ge=0)  # u/s/sqrt(Hz), bias random walk (density of the bias' driving noise)
    bias_correlation_time: float = num(math.inf, gt=0)  # s, Gauss-Markov time constant (inf: random walk)
    turn_on_bias_sigma: float = num(0.0, ge=0)  # u, standard deviation of the bias at switch-on


@dataclass  # (not frozen: see ImuAxis)
class ImuParams:
    """The IMU: gyroscope, accelerometer, sample rate and position on the airframe."""

    gyro: ImuAxis = field(default_factory=ImuAxis)
    accel: ImuAxis = field(default_factory=ImuAxis)
    rate: float = num(500.0, gt=0)  # Hz, sample rate (divides the control rate)
    position: tuple[float, float, float] = num((0.0, 0.0, 0.0), gt=-1, lt=1, length=3)  # m, body frame, from the CoM


#: PX4 gazebo_imu_plugin defaults (ADIS16448): gyro 3.39e-4 rad/s/sqrt(Hz), 3.88e-5 rad/s^2/sqrt(Hz),
#: 1000 s, 0.0087 rad/s (0.5 deg/s); accelerometer 4.0e-3 m/s^2/sqrt(Hz), 6.0e-3 m/s^3/sqrt(Hz), 300 s,
#: 0.196 m/s^2
ADIS16448 = ImuParams(
    gyro=ImuAxis(3.3937e-4, 3.8785e-5, 1000.0, 0.0087),
    accel=ImuAxis(4.0e-3, 6.0e-3, 300.0, 0.196),
)


@functools.cache
def _recursion() -> ctypes.CDLL:
    """``csrc/gauss_markov.c``: the bias recursion in one C loop (a window of 250 periods: ~0.006 us a
    vehicle and period for 1,000 vehicles, ~0.08 for one, where the call's overhead dominates)."""
    lib = clib.load("gauss_markov", ["-O2", "-fPIC", "-shared", "-std=c99", "-ffp-contract=off"])
    lib.qn_gauss_markov.restype = None
    lib.qn_gauss_markov.argtypes = [ctypes.c_int64, ctypes.c_int64, ctypes.c_double, *[ctypes.c_void_p] * 3]
    return lib


def gauss_markov(phi: float, state: np.ndarray, drive: np.ndarray) -> np.ndarray:
    """``b_k`` of ``b_{k+1} = phi b_k + drive_k`` for ``drive (n, ...)`` from ``b_0 = state (...)``,
    ``(n, ...)``; ``state`` becomes ``b_n`` in place (C-contiguous float64). The same bits as numpy's
    ``phi * b + drive`` step by step."""
    # the C loop writes ``state`` through its pointer and reads ``drive`` as (n, state.size)
    if not (state.flags.c_contiguous and state.dtype == np.float64):
        raise ValueError("gauss_markov: state must be a C-contiguous float64 array (it is updated in place)")
    if drive.shape[1:] != state.shape:
        raise ValueError(f"gauss_markov: drive {drive.shape} is not (n, *{state.shape})")
    d = np.ascontiguousarray(drive, dtype=np.float64)
    out = np.empty_like(d)
    ptr = ctypes.c_void_p
    _recursion().qn_gauss_markov(
        d.shape[0], state.size, phi, ptr(d.ctypes.data), ptr(out.ctypes.data), ptr(state.ctypes.data)
    )
    return out


class _Noise:
    """White noise plus a Gauss-Markov (or random-walk) bias plus a turn-on bias, for ``B`` vehicles.

    The bias steps every ``dt`` s; the white noise has the standard deviation of one sample every
    ``dt_sample`` s (the sensor's own period, >= ``dt`` when it is held between samples)."""

    def __init__(
        self, axis: ImuAxis, dt: float, rngs: Sequence[np.random.Generator], dt_sample: float | None = None
    ) -> None:
        self.rngs = list(rngs)
        self.sigma_white = axis.noise_density / math.sqrt(dt if dt_sample is None else dt_sample)
        tau = axis.bias_correlation_time
        if math.isinf(tau):
            self.phi, self.sigma_bias = 1.0, axis.random_walk * math.sqrt(dt)
        else:
            self.phi = math.exp(-dt / tau)
            self.sigma_bias = axis.random_walk * math.sqrt(tau * (1.0 - self.phi**2) / 2.0)
        self.bias = np.array([axis.turn_on_bias_sigma * g.standard_normal(3) for g in self.rngs]).reshape(-1, 3)

    def parts(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """The next ``n`` steps' bias and white noise, ``(n, B, 3)`` each; the bias steps after each.
        Per vehicle and step six normal draws (three white, three driving the bias), so ``n`` at once
        equals ``n`` calls of one, to the bit."""
        w = np.stack([g.standard_normal((n, 6)) for g in self.rngs], axis=1)  # (n, B, 6)
        drive = self.sigma_bias * w[..., 3:]
        bias = gauss_markov(self.phi, self.bias, drive)
        return bias, self.sigma_white * w[..., :3]

    def series(self, n: int) -> np.ndarray:
        """Bias plus white noise of the next ``n`` steps, ``(n, B, 3)``."""
        bias, white = self.parts(n)
        return bias + white


def specific_force(t: Truth, r: Tensor, g: Tensor) -> Tensor:
    """Noise-free specific force at the IMU ``(B, 3)`` m/s^2, body frame: ``R^T (a - g e3) + dOmega x r
    + Omega x (Omega x r)`` with ``r (3,)`` m the IMU's position (body) and ``g`` m/s^2."""
    f = t.a - torch.stack([torch.zeros_like(g), torch.zeros_like(g), g]).expand_as(t.a)
    fb = matvec(t.R.transpose(-1, -2), f)
    rr = r.expand_as(t.Omega)
    return fb + torch.linalg.cross(t.dOmega, rr) + torch.linalg.cross(t.Omega, torch.linalg.cross(t.Omega, rr))


class ImuState(NamedTuple):
    held: Tensor  # (B, 6): the last sample, gyro then accel, held between samples


class ImuParamsT(NamedTuple):
    r: Tensor  # (3,) m
    g: Tensor  # m/s^2


@SENSORS.register("imu")
class ImuSensor:
    """The IMU as a sensor of the loop (:class:`~quadnn.sensors.protocol.Sensor`): columns
    ``gyro_1..3`` (rad/s) and ``accel_1..3`` (m/s^2), sampled every ``1 / params.rate`` s and held.
    Noise row per period: gyro bias, gyro white, accel bias, accel white (3 each), then 1 where a
    sample is taken (13 columns); the bias processes step every control period."""

    Params = ImuParams
    name = "imu"
    columns: tuple[str, ...] = ("gyro_1", "gyro_2", "gyro_3", "accel_1", "accel_2", "accel_3")
    n_noise = 13

    def __init__(self, params: ImuParams, control_rate: float, g: float = 9.81, key: str = "sensors.imu") -> None:
        check_fields(params, key)
        check_fields(params.gyro, f"{key}.gyro")
        check_fields(params.accel, f"{key}.accel")
        self.params, self.g, self.rate, self.key = params, g, params.rate, key
        self.control_rate = control_rate
        self.every = sample_periods(params.rate, control_rate, f"{key}.rate")
        self._k = 0

    def start(self, rngs: Sequence[np.random.Generator]) -> None:
        dt = 1.0 / self.control_rate
        self._gyro = _Noise(self.params.gyro, dt, rngs, dt * self.every)
        self._accel = _Noise(self.params.accel, dt, rngs, dt * self.every)
        self._k = 0

    def noise(self, n: int) -> np.ndarray:
        bg, wg = self._gyro.parts(n)
        ba, wa = self._accel.parts(n)
        fresh = ((self._k + np.arange(n)) % self.every == 0).astype(float)
        self._k += n
        return np.concatenate([bg, wg, ba, wa, np.broadcast_to(fresh[:, None, None], (n, bg.shape[1], 1))], -1)

    def parameters(self) -> ImuParamsT:
        return ImuParamsT(
            torch.tensor(self.params.position, dtype=torch.float64), torch.tensor(self.g, dtype=torch.float64)
        )

    def initial_state(self, batch: int) -> ImuState:
        return ImuState(torch.zeros(batch, 6, dtype=torch.float64))

    def measure(self, truth: Truth, noise: Tensor, state: ImuState, p: ImuParamsT) -> tuple[Tensor, ImuState]:
        gyro = truth.Omega + noise[:, 0:3] + noise[:, 3:6]
        accel = specific_force(truth, p.r, p.g) + noise[:, 6:9] + noise[:, 9:12]
        z = torch.where(noise[:, 12:13] > 0, torch.cat([gyro, accel], -1), state.held)
        return z, ImuState(z)


class Imu:
    """An IMU on ``B`` vehicles sampled every ``1 / params.rate`` s, outside a flight (noise
    studies, tests); ``rngs`` one generator per vehicle. The loop flies :class:`ImuSensor`."""

    def __init__(self, params: ImuParams, rngs: Sequence[np.random.Generator], g: float = 9.81) -> None:
        dt = 1.0 / params.rate
        self.params, self.g = params, g
        # each vehicle's generator feeds the gyroscope first, then the accelerometer, sample by sample
        self._gyro = _Noise(params.gyro, dt, rngs)
        self._accel = _Noise(params.accel, dt, rngs)

    def noise(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """The gyroscope's and the accelerometer's next ``n`` samples of bias plus noise ``(n, B, 3)``
        each (what :meth:`measure` adds, for a noise study without a flight: Allan deviations). Note
        the order of draws differs from ``n`` calls of :meth:`measure` (gyroscope first here)."""
        return self._gyro.series(n), self._accel.series(n)

    @property
    def biases(self) -> tuple[np.ndarray, np.ndarray]:
        """The gyroscope's and the accelerometer's current biases ``(B, 3)`` (the truth an estimator seeks)."""
        return self._gyro.bias.copy(), self._accel.bias.copy()

    def specific_force(self, a: np.ndarray, R: np.ndarray, Omega: np.ndarray, dOmega: np.ndarray) -> np.ndarray:
        """:func:`specific_force` on numpy arrays: ``a (B, 3)``, ``R (B, 3, 3)``, ``Omega``, ``dOmega (B, 3)``."""
        T = torch.from_numpy
        truth = Truth(T(a * 0), T(a * 0), T(np.asarray(R, float)), T(np.asarray(Omega, float)), T(np.asarray(a, float)),
                      T(np.asarray(dOmega, float)))  # fmt: skip
        r = torch.tensor(self.params.position, dtype=torch.float64)
        return specific_force(truth, r, torch.tensor(self.g, dtype=torch.float64)).numpy()

    def measure(
        self, a: np.ndarray, R: np.ndarray, Omega: np.ndarray, dOmega: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """One sample: ``(gyro (B, 3) rad/s, accel (B, 3) m/s^2)``, each the truth plus bias and noise."""
        return Omega + self._gyro.series(1)[0], self.specific_force(a, R, Omega, dOmega) + self._accel.series(1)[0]
