"""Wind as a field over space: the base of spatial models and where the plant meets them.

A spatial model (``uniform = False``) gives the wind at any points, ``w(t, x)``; once per control
period the loop evaluates it at each vehicle's centre of mass and its four rotor hubs,
``x + R r_j`` (:func:`airframe_points`), and feeds the plant the centre's wind (``vw``) and each
hub's difference from it (``dvw_j``, :func:`plant_wind`); docs/model.md section 11.

Why the hubs' winds and not the centre's wind and its gradient: the FMU's rotors then meet the
field exactly where they are, whatever its shape (a gust front or a tabulated field sharper than
the airframe is not linearised), a user's field needs no gradient, and the inputs' default (zero
offsets) is the uniform field, so an importer that sets ``vw`` alone flies as before. The points
are taken at the period's start and held over it, as the wind always was: within a 2 ms period a
hub moves by ``|v| dt`` (2 cm at 10 m/s), far below the scales of the fields here.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from quadnn.compiled import loop1
from quadnn.wind.base import FieldSampler, WindModel, WindSampler, realise

#: points per vehicle: the centre of mass, then the hubs of rotors 1..4
N_POINTS = 5


def number(name: str, v: float, above: float | None = None) -> float:
    """``v`` as a float, or a ValueError naming ``name``: not a finite number, or not ``> above``."""
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise ValueError(f"{name} = {v!r}: must be a finite number")
    if above is not None and not v > above:
        raise ValueError(f"{name} = {v!r}: must be > {above:g}")
    return float(v)


def vector(name: str, v: Sequence[float]) -> np.ndarray:
    """``v`` as a finite 3-vector, or a ValueError naming ``name``."""
    a = np.asarray(v, dtype=float)
    if a.shape != (3,) or not np.isfinite(a).all():
        raise ValueError(f"{name} = {v!r}: need a finite 3-vector")
    return a


class SpatialField(WindModel):
    """A field ``w(t, x)``: subclass, implement :meth:`velocity` (deterministic fields) or
    :meth:`field` (fields with a random realisation per vehicle), ``@register("name")``."""

    uniform = False

    def velocity(self, t: float, points: np.ndarray) -> np.ndarray:
        """Wind ``(..., 3)`` m/s at time ``t`` s at ``points (..., 3)`` m (inertial, e3 down)."""
        raise NotImplementedError

    def field(self, dt: float, rngs: Sequence[np.random.Generator]) -> FieldSampler:
        return lambda t, points, rows=None: self.velocity(t, points)


class CentreOnly(WindModel):
    """``model`` with every point in the wind at the vehicle's centre: the same flight with the
    field's variation over the airframe removed (an ablation: what the hubs' differences add).
    Draws what ``model`` draws, from the same generators."""

    def __init__(self, model: WindModel) -> None:
        self.model = model
        self.uniform = getattr(model, "uniform", True)

    def data_files(self) -> dict[str, str]:
        return self.model.data_files()

    def realise(self, dt: float, rngs: Sequence[np.random.Generator]) -> tuple[WindSampler, FieldSampler | None]:
        uniform, field = realise(self.model, dt, rngs)
        if field is None:
            return uniform, None
        inner = field

        def at(t: float, points: np.ndarray, rows: slice | None = None) -> np.ndarray:
            return np.broadcast_to(inner(t, points, rows)[:, :1], points.shape).copy()

        return uniform, at


def airframe_points(out: np.ndarray, rotors: np.ndarray) -> np.ndarray:
    """Each vehicle's centre and rotor hubs, inertial: ``(B, 5, 3)`` m from plant outputs
    ``out (B, >= 22)`` and the hubs' body positions ``rotors (4, 3)`` m. Computed by the native
    loop's C (:func:`quadnn.compiled.loop1.airframe_points`), the one description both loops use."""
    return loop1.airframe_points(out, rotors)


def plant_wind(w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The plant's wind inputs from the field at :func:`airframe_points` ``w (B, 5, 3)`` m/s: the
    centre's ``vw (B, 3)`` and the hubs' offsets ``dvw (B, 12)`` (rotor-major, ``dvw_ji``; the
    native loop's C, :func:`quadnn.compiled.loop1.hub_offsets`)."""
    return w[:, 0], loop1.hub_offsets(w)


def check_field(sample: FieldSampler, t: float, points: np.ndarray) -> np.ndarray:
    """``sample(t, points)`` as a float array, or a ValueError naming what is wrong with it
    (shape, finiteness): a plug-in field's bugs stop before flight (quadnn.config probes it)."""
    w = np.asarray(sample(t, points), dtype=float)
    if w.shape != points.shape:
        raise ValueError(f"the wind field gives shape {w.shape} at points of shape {points.shape} (need the same)")
    if not np.isfinite(w).all():
        b, p = np.argwhere(~np.isfinite(w).all(-1))[0]
        raise ValueError(
            f"the wind field is non-finite ({w[b, p].tolist()} m/s) at t = {t:g} s, x = {points[b, p].tolist()} m"
            " (outside a tabulated field's grid?)"
        )
    return w
