"""Deterministic wind models: none, constant, discrete 1-cos gust, sinusoid, recorded CSV profile."""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from quadnn.datafiles import DEFAULT_LIMIT_MB, read_bytes
from quadnn.wind.base import WindModel, WindSampler, register, with_window


def _vec(v: Sequence[float] | np.ndarray) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    if a.shape != (3,) or not np.isfinite(a).all():
        raise ValueError(f"expected a finite 3-vector (m/s, inertial), got {v!r}")
    return a


def _finite(name: str, v: float) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float) or not np.isfinite(v):
        raise ValueError(f"{name} = {v!r}: must be a finite number")
    return float(v)


@register("none")
class NoWind(WindModel):
    def sampler(self, dt: float, rngs: Sequence[np.random.Generator]) -> WindSampler:
        batch = len(rngs)
        zero = np.zeros((batch, 3))
        return with_window(lambda t: zero, lambda ts: np.zeros((len(ts), batch, 3)))


@register("constant")
class Constant(WindModel):
    """Mean wind ``velocity`` (m/s, inertial)."""

    def __init__(self, velocity: Sequence[float] = (0.0, 0.0, 0.0)) -> None:
        self.velocity = _vec(velocity)

    def sampler(self, dt: float, rngs: Sequence[np.random.Generator]) -> WindSampler:
        batch = len(rngs)
        w = np.broadcast_to(self.velocity, (batch, 3)).copy()
        return with_window(lambda t: w, lambda ts: np.broadcast_to(w, (len(ts), batch, 3)))


@register("gust")
class Gust(WindModel):
    """Discrete 1-cos gust: ``amplitude/2 (1 - cos(2 pi (t - start)/duration))`` on ``[start, start + duration]``.

    Peaks at ``amplitude`` (m/s, inertial) half way; zero outside (MIL-F-8785C discrete gust shape,
    as a full pulse).
    """

    def __init__(
        self, amplitude: Sequence[float] = (3.0, 0.0, 0.0), start: float = 10.0, duration: float = 2.0
    ) -> None:
        if not _finite("gust duration", duration) > 0:
            raise ValueError(f"gust duration = {duration!r} s: must be > 0")
        self.amplitude, self.start, self.duration = _vec(amplitude), _finite("gust start", start), float(duration)

    def _phase(self, t: float) -> float | None:
        """Where ``t`` lies in the pulse, in ``[0, 1]``; ``None`` outside it."""
        s = (t - self.start) / self.duration
        return None if s < 0 or s > 1 else s

    def _pulse(self, s: float | np.ndarray) -> np.ndarray:
        """The wind at phase ``s`` of the pulse: ``(3,)``, or ``(n, 3)`` for phases ``(n, 1)``."""
        return 0.5 * self.amplitude * (1 - np.cos(2 * np.pi * s))

    def __call__(self, t: float) -> np.ndarray:
        s = self._phase(t)
        return np.zeros(3) if s is None else self._pulse(s)

    def sampler(self, dt: float, rngs: Sequence[np.random.Generator]) -> WindSampler:
        batch = len(rngs)
        calm = np.zeros((batch, 3))
        calm.flags.writeable = False  # shared by every period outside the pulse

        def sample(t: float) -> np.ndarray:
            s = self._phase(t)
            return calm if s is None else np.broadcast_to(self._pulse(s), (batch, 3))

        def window(ts: np.ndarray) -> np.ndarray:  # the same operations, element by element
            s = (np.asarray(ts, float) - self.start) / self.duration
            inside = (s >= 0) & (s <= 1)
            out = np.zeros((len(s), 3))
            out[inside] = self._pulse(s[inside][:, None])
            return np.broadcast_to(out[:, None, :], (len(s), batch, 3))

        return with_window(sample, window)


@register("sinusoid")
class Sinusoid(WindModel):
    """``amplitude sin(2 pi frequency t + phase)`` per axis (m/s, Hz, rad)."""

    def __init__(
        self,
        amplitude: Sequence[float] = (1.0, 0.0, 0.0),
        frequency: Sequence[float] = (0.2, 0.0, 0.0),
        phase: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> None:
        self.amplitude, self.frequency, self.phase = _vec(amplitude), _vec(frequency), _vec(phase)

    def sampler(self, dt: float, rngs: Sequence[np.random.Generator]) -> WindSampler:
        batch = len(rngs)

        def wave(t: float | np.ndarray) -> np.ndarray:  # (3,) at a time, (n, 3) at times (n, 1)
            return self.amplitude * np.sin(2 * np.pi * self.frequency * t + self.phase)

        def window(ts: np.ndarray) -> np.ndarray:  # the sampler's operations, element by element
            t = np.asarray(ts, float)[:, None]
            return np.broadcast_to(wave(t)[:, None, :], (len(t), batch, 3))

        return with_window(lambda t: np.broadcast_to(wave(t), (batch, 3)), window)


@register("csv")
class CSVProfile(WindModel):
    """Recorded wind from a CSV with columns ``t, vw_1, vw_2, vw_3`` (s, m/s inertial).

    Linear interpolation in time; the first and last samples are held outside the record. A
    relative ``path`` that does not exist from the cwd is looked up in the package's ``quadnn/data/``.
    The file is read bounded (a regular file of at most ``max_mb`` MB, :mod:`quadnn.datafiles`)
    and its content hash is part of the job's identity.
    """

    def __init__(self, path: str, time_scale: float = 1.0, max_mb: float = DEFAULT_LIMIT_MB) -> None:

        if not _finite("time_scale", time_scale) > 0:
            raise ValueError(f"time_scale = {time_scale!r}: must be > 0")
        self.path = Path(path)
        shipped = Path(__file__).resolve().parents[1] / "data" / self.path.name  # quadnn/data/
        if not self.path.is_absolute() and not self.path.exists() and shipped.exists():
            self.path = shipped
        if not self.path.exists():
            raise FileNotFoundError(f"wind profile {self.path} does not exist")
        data, self.sha256 = read_bytes(self.path, max_mb)
        try:
            df = pd.read_csv(io.BytesIO(data))
        except Exception as exc:
            raise ValueError(f"{self.path}: not a readable CSV ({exc})") from None
        missing = {"t", "vw_1", "vw_2", "vw_3"} - set(df.columns)
        if missing:
            raise ValueError(f"{self.path}: missing columns {sorted(missing)}; need t, vw_1, vw_2, vw_3")
        try:
            self.t = df["t"].to_numpy(float) * time_scale
            self.values = df[["vw_1", "vw_2", "vw_3"]].to_numpy(float)
        except ValueError as exc:
            raise ValueError(f"{self.path}: non-numeric values ({exc})") from None
        bad = ~np.isfinite(np.column_stack([self.t, self.values])).all(1)
        if bad.any():
            raise ValueError(f"{self.path}: non-finite value in data row {int(np.flatnonzero(bad)[0]) + 1}")
        if len(self.t) == 0 or np.any(np.diff(self.t) <= 0):
            raise ValueError(f"{self.path}: column t must be non-empty and strictly increasing")

    def data_files(self) -> dict[str, str]:
        return {str(self.path.resolve()): self.sha256}

    def __call__(self, t: float) -> np.ndarray:
        return np.array([np.interp(t, self.t, self.values[:, i]) for i in range(3)])

    def sampler(self, dt: float, rngs: Sequence[np.random.Generator]) -> WindSampler:
        batch = len(rngs)

        def window(ts: np.ndarray) -> np.ndarray:  # np.interp element by element: the calls' values
            t = np.asarray(ts, float)
            w = np.stack([np.interp(t, self.t, self.values[:, i]) for i in range(3)], axis=-1)
            return np.broadcast_to(w[:, None, :], (len(t), batch, 3))

        return with_window(lambda t: np.broadcast_to(self(t), (batch, 3)), window)
