"""The wind interface, the registry and the sum of models."""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping, Sequence
from typing import Protocol, TypeVar

import numpy as np

from quadnn.registry import WIND_MODELS as WIND_MODELS

register = WIND_MODELS.register


class WindSampler(Protocol):  # noqa: D101
    def __call__(self, t: float) -> np.ndarray:
        """Wind at grid time ``t`` (called with ``t = 0, dt, 2 dt, ...``), ``(batch, 3)`` m/s."""


class FieldSampler(Protocol):  # noqa: D101
    def __call__(self, t: float, points: np.ndarray, rows: slice | None = None) -> np.ndarray:
        """Wind at grid time ``t`` at ``points (n, P, 3)`` m (inertial) of the vehicles ``rows`` of the
        batch (``None``: all, ``n = batch``), row by row: ``(n, P, 3)`` m/s. A pure function of its
        arguments: the C loop asks for chunks of vehicles, and not in time order across chunks."""


def calm(batch: int) -> WindSampler:
    """A sampler of zero wind for ``batch`` vehicles (with its window)."""
    zero = np.zeros((batch, 3))
    sample = with_window(lambda t: zero, lambda ts: np.zeros((len(ts), batch, 3)))
    setattr(sample, "calm", True)  # noqa: B010 (a sum leaves it out)
    return sample


def wind_window(sampler: WindSampler, ts: np.ndarray) -> np.ndarray:
    """The sampler's next ``len(ts)`` samples, at the grid times ``ts``: ``(n, batch, 3)``.

    A sampler may carry a ``window(ts)`` attribute that draws them at once (the models here do);
    it must give, to the bit, what as many calls would (``tests/test_native_loop.py``). Without one,
    one call per time.
    """
    window = getattr(sampler, "window", None)
    if window is not None:
        return window(ts)
    return np.stack([sampler(float(t)) for t in ts])


_S = TypeVar("_S", bound=Callable[..., np.ndarray])


def with_window(sample: _S, window: Callable[[np.ndarray], np.ndarray]) -> _S:
    """``sample`` (``t -> (batch, 3)`` m/s) with its ``window`` (``ts (n,) -> (n, batch, 3)`` m/s,
    see :func:`wind_window`) attached."""
    setattr(sample, "window", window)  # noqa: B010 (a function's attribute, which mypy cannot declare)
    return sample


class WindModel:
    """A wind model: uniform (a function of time, :meth:`sampler`) or a field over space
    (``uniform = False``, :meth:`field`; :mod:`quadnn.wind.field`)."""

    #: the same wind everywhere at a time: the plant's centre wind only, drawn ahead in windows
    uniform: bool = True

    def sampler(self, dt: float, rngs: Sequence[np.random.Generator]) -> WindSampler:
        """Start one realisation per vehicle; vehicle ``i`` draws only from ``rngs[i]``."""
        raise NotImplementedError

    def field(self, dt: float, rngs: Sequence[np.random.Generator]) -> FieldSampler:
        """Start one realisation of the field per vehicle (``uniform = False`` models; a uniform
        model has its :meth:`sampler` instead, drawn ahead by the loop)."""
        raise NotImplementedError(f"{type(self).__name__} is uniform: it has a sampler, not a field")

    def realise(self, dt: float, rngs: Sequence[np.random.Generator]) -> tuple[WindSampler, FieldSampler | None]:
        """The uniform part (drawn ahead) and the spatial part (``None``: there is none) of one
        realisation per vehicle; the wind at a point is their sum."""
        if self.uniform:
            return self.sampler(dt, rngs), None
        return calm(len(rngs)), self.field(dt, rngs)

    def data_files(self) -> dict[str, str]:
        """Path -> SHA-256 of every data file the model read (:mod:`quadnn.datafiles`); a model
        that reads a file must report it here, so that the job's identity covers its content."""
        return {}

    def __add__(self, other: WindModel) -> Sum:
        return Sum([self, other])


class Sum(WindModel):
    """Sum of wind models; each part draws from its own child generator of the seed."""

    def __init__(self, parts: Sequence[WindModel]) -> None:
        self.parts = list(parts)

    def data_files(self) -> dict[str, str]:
        return {k: v for p in self.parts for k, v in p.data_files().items()}

    @property
    def uniform(self) -> bool:  # type: ignore[override]
        return all(p.uniform for p in self.parts)

    def sampler(self, dt: float, rngs: Sequence[np.random.Generator]) -> WindSampler:
        uniform, field = self.realise(dt, rngs)
        if field is not None:
            raise TypeError("a sum with a wind field has no time-only sampler: use realise()")
        return uniform

    def realise(self, dt: float, rngs: Sequence[np.random.Generator]) -> tuple[WindSampler, FieldSampler | None]:
        """Each part from its own child generator, ``spawn`` in the order of the parts (so that the
        uniform parts draw what they drew before fields existed); uniform parts summed into the
        sampler, fields into the field."""
        children = [r.spawn(len(self.parts)) for r in rngs]  # (vehicle, part)
        starts = [p.realise(dt, [c[j] for c in children]) for j, p in enumerate(self.parts)]
        samplers = [u for u, _ in starts if not getattr(u, "calm", False)] or [calm(len(rngs))]
        fields = [f for _, f in starts if f is not None]
        return self._sum(samplers), (self._sum_fields(fields) if fields else None)

    @staticmethod
    def _sum_fields(fields: list[FieldSampler]) -> FieldSampler:
        if len(fields) == 1:
            return fields[0]

        def at(t: float, points: np.ndarray, rows: slice | None = None) -> np.ndarray:
            out = np.array(fields[0](t, points, rows), dtype=float)
            for f in fields[1:]:
                out += f(t, points, rows)
            return out

        return at

    @staticmethod
    def _sum(samplers: list[WindSampler]) -> WindSampler:
        def sample(t: float) -> np.ndarray:
            out = samplers[0](t).copy()
            for s in samplers[1:]:
                out += s(t)
            return out

        def window(ts: np.ndarray) -> np.ndarray:
            out = wind_window(samplers[0], ts).copy()
            for s in samplers[1:]:
                out += wind_window(s, ts)
            return out

        return with_window(sample, window)


def realise(
    model: WindModel, dt: float, rngs: Sequence[np.random.Generator]
) -> tuple[WindSampler, FieldSampler | None]:
    """``model.realise(dt, rngs)``; a model written before fields (an object with a ``sampler``
    alone, not a :class:`WindModel`) is uniform: its sampler, no field."""
    if isinstance(model, WindModel) or hasattr(model, "realise"):
        return model.realise(dt, rngs)
    return model.sampler(dt, rngs), None


def make_wind(spec: Mapping | Sequence[Mapping] | None) -> WindModel:
    """Build from a config: ``{"kind": "constant", "velocity": [5, 0, 0]}``, or a list of such (summed).

    An unknown kind or argument fails with the list of allowed ones.
    """
    if spec is None:
        return WIND_MODELS["none"]()
    if isinstance(spec, Sequence) and not isinstance(spec, str | bytes):
        models = [make_wind(s) for s in spec]
        return models[0] if len(models) == 1 else Sum(models)
    spec = dict(spec)
    kind = spec.pop("kind", None)
    cls = WIND_MODELS[kind]
    try:
        return cls(**spec)
    except TypeError as exc:
        allowed = [p for p in inspect.signature(cls.__init__).parameters if p != "self"]
        raise TypeError(f"wind kind {kind!r}: {exc}; allowed arguments: {allowed}") from None
