"""A tabulated wind field from a NetCDF file, as large-eddy simulation codes write them.

The file holds the three wind components on a rectilinear grid: variables ``u, v, w`` (names set by
``variables``) over dimensions ``(time, z, y, x)`` or ``(z, y, x)`` (a steady field), each a
coordinate variable of the same name (names set by ``coords``). The wind at a point is the
multilinear interpolation on that grid (trilinear in space, and linear in time).

Frames: by default the file is in quadnn's inertial frame (``x`` = e1, ``y`` = e2, ``z`` = e3
down, components likewise). ``z_up: true`` reads the usual meteorological convention instead:
``z`` is height and ``w`` positive up; both are negated onto e3 (``x`` and ``y`` are kept, so a
file in east-north-up coordinates is read as ``x`` = e1 east, ``y`` = e2 north: give the
trajectory in those axes).

Outside the grid: ``outside = "error"`` (default) makes the field undefined there (NaN), and the
loop stops a vehicle any of whose points leaves the grid, as failed with a non-finite wind, while
the others fly on; ``"clamp"`` holds the value at the grid's edge on each axis (documented, not
extrapolated), times before the first or after the last one too.

The file is read bounded (:mod:`quadnn.datafiles`) and its SHA-256 is part of the job's identity.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from quadnn.datafiles import DEFAULT_LIMIT_MB, read_bytes
from quadnn.wind.base import register
from quadnn.wind.field import SpatialField

OUTSIDE = ("error", "clamp")
AXES = ("t", "z", "y", "x")  # the order of the data's dimensions


def _axis(name: str, values: np.ndarray, where: str) -> np.ndarray:
    a = np.asarray(values, dtype=float)
    if a.ndim != 1 or len(a) < 2:
        raise ValueError(f"{where}: coordinate {name!r} must be 1-D with at least 2 values, got shape {a.shape}")
    if not np.isfinite(a).all() or np.any(np.diff(a) <= 0):
        raise ValueError(f"{where}: coordinate {name!r} must be finite and strictly increasing")
    return a


@register("netcdf")
class TabulatedField(SpatialField):
    """Wind from ``path`` (NetCDF): ``variables`` u, v, w over ``coords`` (keys t, x, y, z -> the
    file's names; ``t`` absent or null: a steady field); ``z_up``, ``outside`` (module docstring)."""

    def __init__(
        self,
        path: str,
        variables: Sequence[str] = ("u", "v", "w"),
        coords: Mapping[str, str | None] | None = None,
        z_up: bool = False,
        outside: str = "error",
        time_offset: float = 0.0,
        max_mb: float = DEFAULT_LIMIT_MB,
    ) -> None:
        import netCDF4  # imported here: only this model needs it

        if outside not in OUTSIDE:
            raise ValueError(f"netcdf outside = {outside!r}: allowed {list(OUTSIDE)}")
        if not isinstance(z_up, bool):
            raise ValueError(f"netcdf z_up = {z_up!r}: must be true or false")
        if not (isinstance(time_offset, int | float) and math.isfinite(time_offset)):
            raise ValueError(f"netcdf time_offset = {time_offset!r} s: must be a finite number")
        names: dict[str, str | None] = {"t": "time", "z": "z", "y": "y", "x": "x", **dict(coords or {})}
        unknown = set(names) - set(AXES)
        if unknown:
            raise ValueError(f"netcdf coords: unknown keys {sorted(unknown)}; allowed {list(AXES)}")
        if len(variables) != 3:
            raise ValueError(f"netcdf variables = {list(variables)!r}: need the names of the 3 components")
        self.path = Path(path)
        if not self.path.is_file():
            raise FileNotFoundError(f"netcdf wind field {self.path} does not exist")
        data_bytes, self.sha256 = read_bytes(self.path, max_mb)  # the bytes hashed are the bytes read
        where = str(self.path)
        try:
            ds = netCDF4.Dataset(self.path.name, memory=data_bytes)
        except (OSError, ValueError) as exc:
            raise ValueError(f"{where}: not a readable NetCDF file ({exc})") from None
        with ds:
            steady, data = self._read(ds, names, variables, where)
        values = np.stack(data, axis=-1)  # (t?, z, y, x, 3)
        if not np.isfinite(values).all():
            raise ValueError(f"{where}: the wind variables hold non-finite values (fill values?)")
        if z_up:
            values[..., 2] *= -1.0
            self.grid[-3] = -self.grid[-3][::-1]  # height up -> e3 down, still increasing
            values = np.flip(values, axis=values.ndim - 4)
        self.values = np.ascontiguousarray(values)
        self.steady, self.outside, self.time_offset = steady, outside, float(time_offset)

    def _read(self, ds: Any, names: dict[str, str | None], variables: Sequence[str], where: str) -> tuple[bool, list]:
        """The grid (into ``self.grid``) and the three components from an open dataset, checked."""
        ds.set_auto_mask(False)
        steady = names["t"] is None or names["t"] not in ds.variables
        axes = AXES[1:] if steady else AXES
        coord = {a: str(names[a]) for a in axes}
        for a in axes:
            if coord[a] not in ds.variables:
                have = sorted(ds.variables)
                raise ValueError(f"{where}: missing coordinate {a!r} (variable {coord[a]!r}); have {have}")
        self.grid = [_axis(coord[a], ds.variables[coord[a]][:], where) for a in axes]
        data = []
        for v in variables:
            if v not in ds.variables:
                raise ValueError(f"{where}: missing wind variable {v!r}; have {sorted(ds.variables)}")
            var = ds.variables[v]
            want = tuple(coord[a] for a in axes)
            if tuple(var.dimensions) != want:
                raise ValueError(f"{where}: variable {v!r} has dimensions {var.dimensions}, need {want}")
            data.append(np.asarray(var[:], dtype=float))
        return steady, data

    def data_files(self) -> dict[str, str]:
        return {str(self.path.resolve()): self.sha256}

    @staticmethod
    def _locate(axis: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Cell index ``i``, weight ``f`` in [0, 1] (clamped onto the grid) and whether each query
        lies on the grid, on one axis."""
        inside = (q >= axis[0]) & (q <= axis[-1])
        q = np.clip(q, axis[0], axis[-1])
        i = np.clip(np.searchsorted(axis, q, side="right") - 1, 0, len(axis) - 2)
        return i, (q - axis[i]) / (axis[i + 1] - axis[i]), inside

    def velocity(self, t: float, points: np.ndarray) -> np.ndarray:
        queries = [points[..., 2], points[..., 1], points[..., 0]]
        if not self.steady:
            queries.insert(0, np.full(points.shape[:-1], t + self.time_offset))
        located = [self._locate(a, q) for a, q in zip(self.grid, queries, strict=True)]
        cells = [(i, f) for i, f, _ in located]
        out = np.zeros((*points.shape[:-1], 3))
        for corner in np.ndindex(*(2,) * len(cells)):  # 8 or 16 corners of the cell
            idx = tuple(i + c for (i, _), c in zip(cells, corner, strict=True))
            weight = np.ones(points.shape[:-1])
            for (_, f), c in zip(cells, corner, strict=True):
                weight = weight * (f if c else 1.0 - f)
            out += weight[..., None] * self.values[idx]
        if self.outside == "error":
            out[~np.logical_and.reduce([inside for _, _, inside in located])] = np.nan
        return out
