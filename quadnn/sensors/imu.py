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

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from quadnn.ranges import num


@dataclass(frozen=True)
class ImuAxis:
    """One sensor's noise (the same on its three axes), in its own unit ``u`` (rad/s or m/s^2)."""

    noise_density: float = num(0.0, ge=0)  # u/sqrt(Hz), white noise
    random_walk: float = num(0.0, ge=0)  # u/s/sqrt(Hz), bias random walk (density of the bias' driving noise)
    bias_correlation_time: float = num(math.inf, gt=0)  # s, Gauss-Markov time constant (inf: random walk)
    turn_on_bias_sigma: float = num(0.0, ge=0)  # u, standard deviation of the bias at switch-on


@dataclass(frozen=True)
class ImuParams:
    """The IMU: gyroscope, accelerometer, sample rate and position on the airframe."""

    gyro: ImuAxis = field(default_factory=ImuAxis)
    accel: ImuAxis = field(default_factory=ImuAxis)
    rate: float = num(500.0, gt=0)  # Hz
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)  # m, body frame, from the centre of mass


#: PX4 gazebo_imu_plugin defaults (ADIS16448): gyro 3.39e-4 rad/s/sqrt(Hz), 3.88e-5 rad/s^2/sqrt(Hz),
#: 1000 s, 0.0087 rad/s (0.5 deg/s); accelerometer 4.0e-3 m/s^2/sqrt(Hz), 6.0e-3 m/s^3/sqrt(Hz), 300 s,
#: 0.196 m/s^2
ADIS16448 = ImuParams(
    gyro=ImuAxis(3.3937e-4, 3.8785e-5, 1000.0, 0.0087),
    accel=ImuAxis(4.0e-3, 6.0e-3, 300.0, 0.196),
)


class _Noise:
    """White noise plus a Gauss-Markov (or random-walk) bias plus a turn-on bias, for ``B`` vehicles."""

    def __init__(self, axis: ImuAxis, dt: float, rngs: Sequence[np.random.Generator]) -> None:
        self.rngs = list(rngs)
        self.sigma_white = axis.noise_density / math.sqrt(dt)
        tau = axis.bias_correlation_time
        if math.isinf(tau):
            self.phi, self.sigma_bias = 1.0, axis.random_walk * math.sqrt(dt)
        else:
            self.phi = math.exp(-dt / tau)
            self.sigma_bias = axis.random_walk * math.sqrt(tau * (1.0 - self.phi**2) / 2.0)
        self.bias = np.array([axis.turn_on_bias_sigma * g.standard_normal(3) for g in self.rngs]).reshape(-1, 3)

    def series(self, n: int) -> np.ndarray:
        """The next ``n`` samples' noise and bias ``(n, B, 3)``; the bias steps after each sample.
        Per vehicle and sample six normal draws (three white, three driving the bias), so ``n`` at once
        equals ``n`` calls of one, to the bit."""
        w = np.stack([g.standard_normal((n, 6)) for g in self.rngs], axis=1)  # (n, B, 6)
        out = np.empty((n, len(self.rngs), 3))
        for k in range(n):
            out[k] = self.bias + self.sigma_white * w[k, :, :3]
            self.bias = self.phi * self.bias + self.sigma_bias * w[k, :, 3:]
        return out

    def sample(self) -> np.ndarray:
        """One sample's noise and bias ``(B, 3)``."""
        return self.series(1)[0]


class Imu:
    """An IMU on ``B`` vehicles sampled every ``1 / params.rate`` s; ``rngs`` one generator per vehicle."""

    def __init__(self, params: ImuParams, rngs: Sequence[np.random.Generator], g: float = 9.81) -> None:
        dt = 1.0 / params.rate
        self.params, self.g = params, g
        self.r = np.asarray(params.position, float)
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
        """Noise-free specific force at the IMU ``(B, 3)`` m/s^2, body frame, from the inertial
        acceleration ``a (B, 3)``, attitude ``R (B, 3, 3)``, body rate and its derivative ``(B, 3)``."""
        f = a.copy()
        f[:, 2] -= self.g  # a - g e3 (e3 down)
        fb = np.einsum("bji,bj->bi", R, f)  # R^T (a - g e3)
        r = np.broadcast_to(self.r, Omega.shape)
        return fb + np.cross(dOmega, r) + np.cross(Omega, np.cross(Omega, r))

    def measure(
        self, a: np.ndarray, R: np.ndarray, Omega: np.ndarray, dOmega: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """One sample: ``(gyro (B, 3) rad/s, accel (B, 3) m/s^2)``, each the truth plus bias and noise."""
        return Omega + self._gyro.sample(), self.specific_force(a, R, Omega, dOmega) + self._accel.sample()
