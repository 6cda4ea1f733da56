"""The overlapping Allan deviation (IEEE Std 952-1997, annex C), the standard check of an inertial
sensor's noise: white rate noise of density ``N`` gives ``sigma(tau) = N / sqrt(tau)`` (slope -1/2),
a rate random walk of density ``K`` gives ``sigma(tau) = K sqrt(tau / 3)`` (slope +1/2)."""

from __future__ import annotations

import numpy as np


def allan_deviation(rate: np.ndarray, dt: float, taus: np.ndarray) -> np.ndarray:
    """Overlapping Allan deviation of the samples ``rate (n,)`` taken every ``dt`` s at the cluster
    times ``taus (k,)`` s (each rounded to a whole number m of samples, 1 <= m < n/2); same unit as
    ``rate``. With ``theta`` the running integral, ``sigma^2(tau) = sum (theta[i+2m] - 2 theta[i+m] +
    theta[i])^2 / (2 tau^2 (n - 2m))``."""
    x = np.asarray(rate, float)
    theta = np.concatenate([[0.0], np.cumsum(x) * dt])
    n = len(x)
    out = np.empty(len(taus))
    for i, tau in enumerate(np.asarray(taus, float)):
        m = int(round(tau / dt))
        if not 1 <= m < n / 2:
            raise ValueError(f"tau = {tau:g} s needs 1 <= m < n/2 samples (m = {m}, n = {n})")
        d = theta[2 * m :] - 2.0 * theta[m:-m] + theta[: -2 * m]
        out[i] = np.sqrt(np.sum(d * d) / (2.0 * (m * dt) ** 2 * (n + 1 - 2 * m)))
    return out
