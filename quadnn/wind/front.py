"""A travelling discrete gust front: the MIL-F-8785C (3.7.2) 1-cos gust as a shape in space.

The front moves at ``speed`` m/s along the unit vector ``travel``; its leading edge passes the
inertial origin at ``t = start``. A point ``x`` lies ``xi = speed (t - start) - travel . x`` m
behind the leading edge, and the wind there is

    w = 0                                  xi < 0   (not reached yet)
    w = amplitude / 2 (1 - cos(pi xi / length))   0 <= xi <= length  (the ramp)
    w = amplitude                          xi > length  (behind the front)

so the rotors that face the oncoming front (smallest ``travel . x``) feel it first: with the
default ``travel = -e1`` the front comes from ahead of a vehicle heading e1 and meets its front
rotor ``2 d_h / speed`` s before its rear one. For ``pulse = true`` the wind falls back to zero over a second ramp after
``hold`` m at full amplitude (a gust that passes). ``amplitude`` is inertial (m/s), the ramp
length ``length`` m (MIL-F-8785C's ``d_m``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from quadnn.wind.base import register
from quadnn.wind.field import SpatialField, number, vector


@register("gust_front")
class GustFront(SpatialField):
    """A 1-cos front of ``amplitude`` (m/s) over ``length`` m, travelling at ``speed`` m/s along
    ``travel``, its leading edge at the origin at ``start`` s; ``pulse``: back to calm after ``hold`` m."""

    def __init__(
        self,
        amplitude: Sequence[float] = (-4.0, 0.0, 0.0),
        speed: float = 5.0,
        travel: Sequence[float] = (-1.0, 0.0, 0.0),
        start: float = 5.0,
        length: float = 2.0,
        pulse: bool = False,
        hold: float = 0.0,
    ) -> None:
        self.amplitude = vector("gust_front amplitude", amplitude)
        self.speed = number("gust_front speed", speed, 0.0)  # zero: a front that never arrives
        n = vector("gust_front travel", travel)
        if not np.linalg.norm(n) > 0:
            raise ValueError(f"gust_front travel = {travel!r}: must be a nonzero direction")
        self.travel = n / np.linalg.norm(n)
        self.start = number("gust_front start", start)
        self.length = number("gust_front length", length, 0.0)
        if not isinstance(pulse, bool):
            raise ValueError(f"gust_front pulse = {pulse!r}: must be true or false")
        self.pulse = pulse
        self.hold = number("gust_front hold", hold)
        if self.hold < 0:
            raise ValueError(f"gust_front hold = {hold!r} m: must be >= 0")

    def shape(self, xi: np.ndarray) -> np.ndarray:
        """The fraction of the amplitude ``xi`` m behind the leading edge (any shape), in [0, 1]."""
        d = self.length
        ramp = lambda s: 0.5 * (1.0 - np.cos(np.pi * np.clip(s, 0.0, d) / d))  # noqa: E731
        up = ramp(xi)
        if not self.pulse:
            return up
        return up - ramp(xi - d - self.hold)

    def velocity(self, t: float, points: np.ndarray) -> np.ndarray:
        xi = self.speed * (t - self.start) - points @ self.travel
        return self.shape(xi)[..., None] * self.amplitude
