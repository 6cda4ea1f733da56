"""Desired trajectories ``x_d(t)`` with analytic derivatives up to the 4th, and a heading ``b1d``.

``traj(t)`` returns ``(xd, b1d)``: ``xd`` is ``(*b, 5, 3)`` (position, velocity, acceleration,
jerk, snap; inertial, e3 down, so "up" is ``-e3``) and ``b1d`` is ``(*b, 3, 3)`` (the heading
unit vector and its first two derivatives). Parameters may carry a batch shape: each vehicle of
a batch can fly its own trajectory.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np
import torch
from torch import Tensor

from quadnn.registry import TRAJECTORIES as TRAJECTORIES

Vec = Sequence[float] | Tensor  # a 3-vector, or a batch of them


class Trajectory(Protocol):
    """A reference (``Run.trajectory``; registered in :data:`TRAJECTORIES`): at a time ``t`` (s),
    ``xd (*b, 5, 3)``, the position and its first four derivatives (m, m/s, ... m/s^4), and the
    desired heading ``b1d (*b, 3, 3)``. It may carry a ``window(ts)`` (:func:`reference_window`)."""

    def __call__(self, t: float | Tensor) -> tuple[Tensor, Tensor]: ...


def _t(x: Vec | float, dtype: torch.dtype = torch.float64) -> Tensor:
    return torch.as_tensor(x, dtype=dtype)


class Heading:
    """``b1d = [cos psi, sin psi, 0]`` with ``psi = psi0 + psi_rate t`` (rad, rad/s)."""

    def __init__(self, psi0: float | Tensor = 0.0, psi_rate: float | Tensor = 0.0) -> None:
        self.psi0, self.rate = _t(psi0), _t(psi_rate)
        fixed = bool((self.rate == 0).all())
        self._constant = self._eval(torch.tensor(0.0, dtype=torch.float64)) if fixed else None

    def __call__(self, t: float | Tensor) -> Tensor:
        if self._constant is not None and not isinstance(t, Tensor):
            return self._constant  # fixed heading: the same jet at every time
        return self._eval(t)

    def _eval(self, t: float | Tensor) -> Tensor:
        psi = self.psi0 + self.rate * t
        c, s = torch.cos(psi), torch.sin(psi)
        z = torch.zeros_like(c)
        w = self.rate * torch.ones_like(c)
        return torch.stack(
            [torch.stack([c, s, z], -1), torch.stack([-s * w, c * w, z], -1),
             torch.stack([-c * w * w, -s * w * w, z], -1)], dim=-2,
        )  # fmt: skip


class Sinusoid:
    """``x_d = center + velocity t + amplitude * sin(omega t + phase)``, per axis.

    Every trajectory below except the step is one of these; derivatives are exact:
    ``d^k/dt^k sin(w t + p) = w^k sin(w t + p + k pi / 2)``.
    """

    def __init__(
        self,
        center: Vec = (0.0, 0.0, 0.0),
        amplitude: Vec = (0.0, 0.0, 0.0),
        omega: Vec = (0.0, 0.0, 0.0),
        phase: Vec = (0.0, 0.0, 0.0),
        velocity: Vec = (0.0, 0.0, 0.0),
        heading: Heading | None = None,
    ) -> None:
        self.center, self.amplitude = _t(center), _t(amplitude)
        self.omega, self.phase, self.velocity = _t(omega), _t(phase), _t(velocity)
        self.heading = heading or Heading()
        k = torch.arange(5, dtype=torch.float64)[:, None]  # (5, 1) derivative order
        w = self.omega[..., None, :]
        self._amp = self.amplitude[..., None, :] * w.pow(k)  # (*b, 5, 3): A w^k
        self._phase = self.phase[..., None, :] + k * (math.pi / 2)  # (*b, 5, 3)
        self._w = w
        zero = torch.zeros_like(self._amp[..., 2:, :])
        c, vel = torch.broadcast_tensors(self.center, self.velocity)
        self._offset = torch.cat([torch.stack([c, vel], -2).expand(*self._amp.shape[:-2], 2, 3), zero], -2)
        self._drift = torch.cat(
            [vel[..., None, :].expand(*self._amp.shape[:-2], 1, 3), torch.zeros_like(self._amp[..., 1:, :])],
            -2,
        )  # velocity t in row 0

        # copies, not views: pickling for worker processes moves tensor storage to shared memory
        self._np = tuple(a.numpy().copy() for a in (self._amp, self._w, self._phase, self._offset, self._drift))

    def __call__(self, t: float | Tensor) -> tuple[Tensor, Tensor]:
        if not isinstance(t, Tensor):  # the simulation loop: the same formula in numpy, ~5x cheaper per call
            amp, w, phase, offset, drift = self._np
            return torch.from_numpy(amp * np.sin(w * t + phase) + offset + drift * t), self.heading(t)
        t = t[..., None, None]
        xd = self._amp * torch.sin(self._w * t + self._phase) + self._offset + self._drift * t
        return xd, self.heading(t[..., 0, 0])

    def window(self, ts: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """:func:`reference_window` in one numpy evaluation: the float path of :meth:`__call__`
        with a leading time axis (the same operations element by element); ``None`` for a turning
        heading (its torch path is evaluated per time)."""
        if self.heading._constant is None:
            return None
        amp, w, phase, offset, drift = self._np
        t = np.asarray(ts, float).reshape(-1, *([1] * amp.ndim))
        return amp * np.sin(w * t + phase) + offset + drift * t, self.heading._constant.numpy()


class Step:
    """Set-point step from ``start`` to ``end`` at ``t_step``; all derivatives zero."""

    def __init__(
        self,
        start: Vec = (0.0, 0.0, 0.0),
        end: Vec = (1.0, 0.0, 0.0),
        t_step: float = 1.0,
        heading: Heading | None = None,
    ) -> None:
        self.start, self.end, self.t_step = _t(start), _t(end), t_step
        self.heading = heading or Heading()

    def __call__(self, t: float | Tensor) -> tuple[Tensor, Tensor]:
        t = _t(t)
        x = torch.where((t >= self.t_step)[..., None], self.end, self.start)
        xd = torch.cat([x[..., None, :], torch.zeros(*x.shape[:-1], 4, 3, dtype=x.dtype)], dim=-2)
        return xd, self.heading(t)


def reference_window(traj: Trajectory, ts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The reference at the times ``ts`` (s, ``(n,)``): ``xd (n, *b, 5, 3)`` and ``b1d``, ``(n, *b, 3, 3)``
    or one heading for all times, ``(*b, 3, 3)``. Equal to the bit to ``traj(t)`` at each ``t`` (what
    the Python loop evaluates; ``tests/test_native_loop.py``): the trajectory's own ``window`` where it
    has one and it applies, else one call per time."""
    window = getattr(traj, "window", None)
    got = window(ts) if window is not None else None
    if got is not None:
        return got
    pairs = [traj(float(t)) for t in ts]
    return np.stack([x.numpy() for x, _ in pairs]), np.stack([b.numpy() for _, b in pairs])


def hover(position: Sequence[float] = (0.0, 0.0, 0.0), yaw: float = 0.0) -> Sinusoid:
    return Sinusoid(center=position, heading=Heading(yaw))


def circle(center: Vec = (0.0, 0.0, 0.0), radius: float = 1.0, period: float = 10.0, yaw: float = 0.0) -> Sinusoid:
    w = 2 * math.pi / period
    return Sinusoid(center, (radius, radius, 0.0), (w, w, 0.0), (math.pi / 2, 0.0, 0.0), heading=Heading(yaw))


def lissajous(
    center: Vec = (0.0, 0.0, 0.0),
    amplitude: Vec = (1.0, 1.0, 0.0),
    frequency: Vec = (0.1, 0.2, 0.0),
    phase: Vec = (0.0, 0.0, 0.0),
    yaw: float = 0.0,
) -> Sinusoid:
    """Frequencies in Hz."""
    w = tuple(2 * math.pi * f for f in frequency)
    return Sinusoid(center, amplitude, w, phase, heading=Heading(yaw))


def figure8(center: Vec = (0.0, 0.0, 0.0), size: float = 2.0, period: float = 10.0, yaw: float = 0.0) -> Sinusoid:
    """Lissajous 1:2 figure-eight: ``x = size sin(w t)``, ``y = (size/2) sin(2 w t)``."""
    w = 2 * math.pi / period
    return Sinusoid(center, (size, size / 2, 0.0), (w, 2 * w, 0.0), heading=Heading(yaw))


def helix(
    center: Vec = (0.0, 0.0, 0.0),
    radius: float = 1.0,
    period: float = 10.0,
    climb_rate: float = 0.2,
    yaw: float = 0.0,
) -> Sinusoid:
    """Circle in the e1-e2 plane climbing at ``climb_rate`` m/s (up is -e3)."""
    w = 2 * math.pi / period
    return Sinusoid(
        center,
        (radius, radius, 0.0),
        (w, w, 0.0),
        (math.pi / 2, 0.0, 0.0),
        velocity=(0.0, 0.0, -climb_rate),
        heading=Heading(yaw),
    )


def step(start: Vec = (0.0, 0.0, 0.0), end: Vec = (1.0, 0.0, 0.0), t_step: float = 1.0, yaw: float = 0.0) -> Step:
    return Step(start, end, t_step, Heading(yaw))


TRAJECTORIES.update(
    {
        "hover": hover,
        "step": step,
        "circle": circle,
        "lissajous": lissajous,
        "figure8": figure8,
        "helix": helix,
    }
)


def make_trajectory(name: str, **kwargs: Any) -> Trajectory:
    """Build a trajectory by registry name; an unknown name lists the known ones."""
    return TRAJECTORIES[name](**kwargs)
