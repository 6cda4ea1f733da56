"""Boundary-layer wind shear: the mean wind's growth with height above the ground.

Two profiles of the horizontal wind speed ``u(h)`` at height ``h`` above ground:

- ``log``: ``u_ref ln(h / z0) / ln(h_ref / z0)``, the low-altitude profile of MIL-HDBK-1797
  (section 4.9.1, after MIL-F-8785C 3.7.3.3) with ``h_ref = 20 ft = 6.096 m`` and the surface
  roughness ``z0 = 0.15 ft = 0.0457 m`` it gives for flight phase C (terminal flight, near the ground);
- ``power``: ``u_ref (h / h_ref)^exponent``, the engineering power law (``1/7`` for neutral
  stability over open country, Counihan 1975; ESDU 85020 tabulates others).

Heights: ``h = h_origin - x_3`` (``x_3`` points down; ``h_origin`` is the height of the inertial
origin above ground). Below ``z0`` (log) or at ``h <= 0`` (power) the wind is zero: the profile's
own value at the ground, not an extrapolation (documented clamp). The wind blows horizontally toward
the heading ``direction`` (deg from e1 toward e2), as ``wind.direction`` does.
"""

from __future__ import annotations

import math

import numpy as np

from quadnn.wind.base import register
from quadnn.wind.field import SpatialField, number

FT = 0.3048  # m
PROFILES = ("log", "power")


@register("shear")
class Shear(SpatialField):
    """Horizontal wind ``u(h)`` toward ``direction``: ``u_ref`` m/s at ``h_ref`` m; ``profile``
    ``log`` (roughness ``z0`` m) or ``power`` (``exponent``); ``h_origin`` m: the origin's height."""

    def __init__(
        self,
        u_ref: float = 5.0,
        h_ref: float = 20 * FT,
        profile: str = "log",
        z0: float = 0.15 * FT,
        exponent: float = 1.0 / 7.0,
        direction: float = 0.0,
        h_origin: float = 10.0,
    ) -> None:
        if profile not in PROFILES:
            raise ValueError(f"shear profile = {profile!r}: allowed {list(PROFILES)}")
        if isinstance(u_ref, bool) or not isinstance(u_ref, int | float) or not abs(u_ref) <= 100:
            raise ValueError(f"shear u_ref = {u_ref!r} m/s: must be a finite number in [-100, 100]")
        self.u_ref, self.profile = float(u_ref), profile
        self.h_ref, self.z0 = number("shear h_ref", h_ref, 0.0), number("shear z0", z0, 0.0)
        self.exponent = number("shear exponent", exponent, 0.0)
        if profile == "log" and not self.h_ref > self.z0:
            raise ValueError(f"shear h_ref = {h_ref!r} m: must be above z0 = {z0!r} m")
        if not (isinstance(h_origin, int | float) and math.isfinite(h_origin)):
            raise ValueError(f"shear h_origin = {h_origin!r} m: must be a finite number")
        if not (isinstance(direction, int | float) and math.isfinite(direction)):
            raise ValueError(f"shear direction = {direction!r} deg: must be a finite number")
        d = math.radians(direction)
        self.heading = np.array([math.cos(d), math.sin(d), 0.0])
        self.h_origin = float(h_origin)

    def speed(self, h: np.ndarray) -> np.ndarray:
        """``u(h)`` m/s at heights ``h`` m above ground (any shape)."""
        h = np.asarray(h, dtype=float)
        if self.profile == "log":
            ratio = np.log(np.maximum(h, self.z0) / self.z0) / math.log(self.h_ref / self.z0)
        else:
            ratio = (np.maximum(h, 0.0) / self.h_ref) ** self.exponent
        return self.u_ref * ratio

    def velocity(self, t: float, points: np.ndarray) -> np.ndarray:
        u = self.speed(self.h_origin - points[..., 2])
        return u[..., None] * self.heading
