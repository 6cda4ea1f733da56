"""Whether a logged flight is what the controller says it is: ``Omega_c`` against the rate of the
logged ``R_c``, ``dOmega_c`` against the rate of the logged ``Omega_c`` (tests/test_estimates.py,
experiments/rate_scan.py). Inputs are one vehicle's time series (:func:`quadnn.simulation.fly`)."""

from __future__ import annotations

import numpy as np
import pandas as pd

AX = ("1", "2", "3")


def columns(ts: pd.DataFrame, name: str) -> np.ndarray:
    """``(n, 3)``: the columns ``name_1..3``."""
    return ts[[f"{name}_{i}" for i in AX]].to_numpy()


def rate_of_Rc(ts: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
    """``t`` and the body rate of the logged ``R_c`` by central differences, ``vee(R_c^T dR_c/dt)``, at
    the interior rows (truncation O(dt^2 |d^3 R_c|); dt = 2 ms at 500 Hz)."""
    t = ts.t.to_numpy()
    Rc = ts[[f"Rc_{i}{j}" for i in AX for j in AX]].to_numpy().reshape(-1, 3, 3)
    dRc = (Rc[2:] - Rc[:-2]) / (t[2:] - t[:-2])[:, None, None]
    S = np.einsum("nji,njk->nik", Rc[1:-1], dRc)
    return t[1:-1], 0.5 * np.stack([S[:, 2, 1] - S[:, 1, 2], S[:, 0, 2] - S[:, 2, 0], S[:, 1, 0] - S[:, 0, 1]], 1)


def relative_rms(est: np.ndarray, true: np.ndarray) -> float:
    """``RMS(est - true) / RMS(true)`` over rows, the 2-norm over the axes."""
    return float(np.sqrt(((est - true) ** 2).sum(1).mean() / (true**2).sum(1).mean()))


def omega_c_error(ts: pd.DataFrame, after: float = 0.1) -> float:
    """Relative RMS of the analytic ``Omega_c`` against the rate of the logged ``R_c``, after ``after`` s."""
    t, fd = rate_of_Rc(ts)
    keep = t >= after
    return relative_rms(columns(ts, "Omega_c")[1:-1][keep], fd[keep])


def domega_c_error(ts: pd.DataFrame, after: float = 0.1) -> float:
    """Relative RMS of the analytic ``dOmega_c`` against central differences of the logged ``Omega_c``."""
    t, W = ts.t.to_numpy(), columns(ts, "Omega_c")
    fd = (W[2:] - W[:-2]) / (t[2:] - t[:-2])[:, None]
    keep = t[1:-1] >= after
    return relative_rms(columns(ts, "dOmega_c")[1:-1][keep], fd[keep])
