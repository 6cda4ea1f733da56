"""Dryden turbulence (MIL-F-8785C; MIL-HDBK-1797 as an option), per axis from unit white noise.

Forms (docs/model.md section 7), with ``V`` the mean airspeed:

- ``H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u/V) s)``
- ``H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v/V) s) / (1 + (L_v/V) s)^2``, ``H_w`` alike
- MIL-HDBK-1797: ``H_v = sigma_v sqrt(2 L_v/(pi V)) (1 + 2 sqrt(3) (L_v/V) s) / (1 + 2 (L_v/V) s)^2``
  with ``L_v = L_u / 2``, ``L_w = h / 2``.

White noise of unit one-sided PSD has intensity ``pi``. Each filter is realised in state space,
discretised exactly (zero-order hold of the state transition, process-noise covariance by Van
Loan) and started from its stationary covariance, so the output RMS is ``sigma`` for every time
step and from ``t = 0``. Axes: ``u`` along the mean wind (e1 if there is none), ``v`` lateral,
``w`` vertical.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.linalg import expm, solve_discrete_lyapunov

from quadnn.wind.base import WindModel, WindSampler, register, with_window

FT = 0.3048  # m
KT = 0.514444  # m/s
#: doubles per buffer of the batched filter (16 MB): bounds the turbulence's memory per process
CHUNK_VALUES = 2**21

SEVERITY_W20_KT = {"light": 15.0, "moderate": 30.0, "severe": 45.0}


def low_altitude_scales(
    h_m: float, w20_ms: float, spec: str = "mil-f-8785c"
) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """``(sigma_u, sigma_v, sigma_w)`` m/s and ``(L_u, L_v, L_w)`` m below 1000 ft."""
    if not (math.isfinite(h_m) and h_m > 0):
        raise ValueError(f"dryden altitude = {h_m!r} m: must be a finite number > 0")
    h = min(max(h_m / FT, 10.0), 1000.0)  # ft; the forms hold for 10 ft <= h < 1000 ft (configs must be inside)
    k = 0.177 + 0.000823 * h
    L_w, L_u = h, h / k**1.2
    s_w = 0.1 * w20_ms
    s_u = s_w / k**0.4
    if spec == "mil-hdbk-1797":
        return (s_u, s_u, s_w), (L_u * FT, L_u / 2 * FT, L_w / 2 * FT)
    return (s_u, s_u, s_w), (L_u * FT, L_u * FT, L_w * FT)


def state_space(sigma: float, L: float, V: float, axis: str, spec: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Continuous ``(A, B, C)`` of the Dryden filter, driven by white noise of intensity ``pi``."""
    T = L / V
    if axis == "u":
        K = sigma * math.sqrt(2 * L / (math.pi * V))
        return np.array([[-1 / T]]), np.array([[1.0]]), np.array([[K / T]])
    if spec == "mil-hdbk-1797":
        K, a, T = sigma * math.sqrt(2 * L / (math.pi * V)), 2 * math.sqrt(3) * T, 2 * T
    else:
        K, a = sigma * math.sqrt(L / (math.pi * V)), math.sqrt(3) * T
    # K (1 + a s) / (1 + T s)^2 in controllable canonical form
    A = np.array([[0.0, 1.0], [-1 / T**2, -2 / T]])
    B = np.array([[0.0], [1.0]])
    C = np.array([[K / T**2, K * a / T**2]])
    return A, B, C


def discretize(A: np.ndarray, B: np.ndarray, dt: float, q: float = math.pi) -> tuple[np.ndarray, np.ndarray]:
    """Exact ``(Ad, Qd)`` for ``dx = A x dt + B dW`` with noise intensity ``q`` (Van Loan 1978)."""
    n = A.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n] = -A
    M[:n, n:] = q * B @ B.T
    M[n:, n:] = A.T
    E = expm(M * dt)
    Ad = E[n:, n:].T
    Qd = Ad @ E[:n, n:]
    return Ad, 0.5 * (Qd + Qd.T)


@register("dryden")
class Dryden(WindModel):
    """Dryden turbulence; set ``severity`` (or ``w20``, m/s) and altitude, or ``sigma`` and ``L`` directly.

    ``airspeed``: the mean wind speed the turbulence is convected with (m/s); a hovering vehicle
    in calm air still needs one, so it is floored at ``min_airspeed``.
    """

    def __init__(
        self,
        severity: str | None = "light",
        w20: float | None = None,
        altitude: float = 10.0,
        airspeed: float = 5.0,
        min_airspeed: float = 1.0,
        sigma: float | Sequence[float] | None = None,
        L: float | Sequence[float] | None = None,
        spec: str = "mil-f-8785c",
        direction: Sequence[float] = (1.0, 0.0, 0.0),
    ) -> None:
        if spec not in ("mil-f-8785c", "mil-hdbk-1797"):
            raise ValueError(f"dryden spec = {spec!r}: allowed ['mil-f-8785c', 'mil-hdbk-1797']")
        if sigma is None or L is None:
            if w20 is None:
                if severity not in SEVERITY_W20_KT:
                    raise ValueError(f"dryden severity = {severity!r}: allowed {sorted(SEVERITY_W20_KT)}")
                w20 = SEVERITY_W20_KT[severity] * KT
            s, ls = low_altitude_scales(altitude, w20, spec)
            sigma = s if sigma is None else sigma
            L = ls if L is None else L
        self.sigma = np.broadcast_to(np.asarray(sigma, float), (3,)).copy()
        self.L = np.broadcast_to(np.asarray(L, float), (3,)).copy()
        if (
            not (np.isfinite(self.sigma).all() and np.isfinite(self.L).all())
            or np.any(self.sigma < 0)
            or np.any(self.L <= 0)
        ):
            raise ValueError(f"dryden sigma = {self.sigma} must be finite >= 0 and L = {self.L} finite > 0")
        if not (np.isfinite(airspeed) and np.isfinite(min_airspeed) and min_airspeed > 0 and airspeed >= 0):
            raise ValueError(f"dryden airspeed = {airspeed!r}, min_airspeed = {min_airspeed!r}: finite, >= 0 and > 0")
        self.V = max(float(airspeed), float(min_airspeed))
        self.spec = spec
        d = np.asarray(direction, float)
        d = d - d[2] * np.array([0, 0, 1.0])
        self.u_dir = d / np.linalg.norm(d) if np.linalg.norm(d) > 0 else np.array([1.0, 0, 0])

    def frame(self) -> np.ndarray:
        """Columns: inertial directions of the u, v, w components (w is up, -e3)."""
        up = np.array([0.0, 0.0, -1.0])
        return np.column_stack([self.u_dir, np.cross(up, self.u_dir), up])

    def filters(self, dt: float) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
        out = []
        for i, axis in enumerate("uvw"):
            A, B, C = state_space(self.sigma[i], self.L[i], self.V, axis, self.spec)
            Ad, Qd = discretize(A, B, dt)
            P = solve_discrete_lyapunov(Ad, Qd)  # stationary covariance
            out.append((Ad, np.linalg.cholesky(Qd + 1e-300 * np.eye(len(Qd))), C, np.linalg.cholesky(P)))
        return out

    def sampler(self, dt: float, rngs: Sequence[np.random.Generator]) -> WindSampler:
        filt = self.filters(dt)
        batch = len(rngs)
        sizes = [len(Ad) for Ad, _, _, _ in filt]
        n = sum(sizes)
        # the three axes as one block-diagonal filter: state s (batch, n), s' = s Ad^T + w Lq^T,
        # wind = s C^T frame^T
        AdT, LqT, Cf = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, 3))
        frame = self.frame()
        o = 0
        for i, ((Ad, Lq, C, _), m) in enumerate(zip(filt, sizes, strict=True)):
            AdT[o : o + m, o : o + m] = Ad.T
            LqT[o : o + m, o : o + m] = Lq.T
            Cf[o : o + m] = np.outer(C[0], frame[:, i])  # axis i's output along its inertial direction
            o += m
        # vehicle i draws its initial state, then its noise in chunks, from rngs[i] only
        init = np.stack([r.standard_normal(n) for r in rngs])
        split = np.cumsum(sizes)[:-1]
        state = np.concatenate(
            [s @ Lp.T for s, (_, _, _, Lp) in zip(np.split(init, split, axis=1), filt, strict=True)], axis=1
        )
        # periods per refill: 2048, fewer for big batches so that each buffer stays within
        # CHUNK_VALUES doubles (2048 periods of 10,000 vehicles would hold ~4 GB of temporaries); the
        # noise stream of a vehicle does not depend on the chunk (numpy draws element by element)
        chunk = int(min(2048, max(16, CHUNK_VALUES // (batch * n))))
        buf: dict[str, Any] = {"wind": None, "k": chunk, "state": state}
        draws = np.empty((batch, chunk, n))  # each vehicle's draws in place, no list to stack

        def refill() -> None:
            # the filter for the next `chunk` periods at once: one small matmul per period here,
            # a row lookup per call below
            for r, d in zip(rngs, draws, strict=True):
                r.standard_normal(out=d)  # the values of r.standard_normal((chunk, n))
            noise = draws.transpose(1, 0, 2) @ LqT  # (chunk, batch, n)
            states = np.empty((chunk, batch, n))
            s = buf["state"]
            for k in range(chunk):
                states[k] = s
                s = s @ AdT + noise[k]
            buf["state"], buf["wind"], buf["k"] = s, states @ Cf, 0

        def sample(t: float) -> np.ndarray:
            if buf["k"] == chunk:
                refill()
            k = buf["k"]
            buf["k"] = k + 1
            return buf["wind"][k]

        def window(ts: np.ndarray) -> np.ndarray:  # the rows as many calls would return them
            parts, n = [], len(ts)
            while n:
                if buf["k"] == chunk:
                    refill()
                k = buf["k"]
                take = min(n, chunk - k)
                parts.append(buf["wind"][k : k + take])
                buf["k"], n = k + take, n - take
            return np.concatenate(parts) if len(parts) != 1 else parts[0]

        return with_window(sample, window)
