"""An independent numpy reference of the plant equations (docs/model.md section 2).

Written from the paper and docs/model.md without looking at the C code's structure: the inflow is
solved in the paper's nondimensional form with ``scipy.optimize.brentq``, forces are summed per
rotor as printed (with the corrections of docs/model.md section 2), and time integration is left to
``scipy.integrate.solve_ivp``. Used by the differential tests against the FMU.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

E3 = np.array([0.0, 0.0, 1.0])


@dataclass
class Params:
    m: float = 4.34
    J: np.ndarray = field(default_factory=lambda: np.diag([0.0820, 0.0845, 0.1377]))
    dh: float = 0.315
    dv: float = -0.007
    rp: float = 0.165
    chord: float = 0.018
    Nb: float = 2.0
    Cla: float = 5.5
    theta0: float = 0.153
    rho: float = 1.184
    CD0: float = 0.008
    C_alpha: float = 0.002
    K_beta: float = 0.25
    C_d: float = 0.1
    g: float = 9.81

    @property
    def s(self) -> float:
        return self.Nb * self.chord / (np.pi * self.rp)

    @property
    def Ap(self) -> float:
        return np.pi * self.rp**2

    @property
    def rotors(self) -> np.ndarray:
        dh, dv = self.dh, self.dv
        return np.array([[dh, 0, dv], [0, -dh, dv], [-dh, 0, dv], [0, dh, dv]], dtype=float)

    def hover(self) -> tuple[float, float]:
        """(C_T, lambda) at hover in still air by fixed-point iteration of the closed form."""
        lam = 0.05
        for _ in range(200):
            ct = self.s * self.Cla / 2 * (self.theta0 / 3 - lam / 2)
            lam = np.sqrt(ct / 2)
        return ct, lam

    @property
    def CT_prime(self) -> float:
        ct, _ = self.hover()
        return ct * self.rho * self.Ap * self.rp**2

    @property
    def C_TQ(self) -> float:
        ct, lam = self.hover()
        return self.rp * (ct * lam + self.CD0 * self.s / 8) / ct


def hat(w: np.ndarray) -> np.ndarray:
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def inflow(p: Params, mux: float, muz: float) -> tuple[float, float]:
    """Solve eq. CT and lambda = C_T / (2 sqrt(mu_x^2 + (lambda + mu_z)^2)); returns (C_T, lambda)."""
    k = p.s * p.Cla / 2

    def ct(lam):
        return k * (p.theta0 * (1 / 3 + mux**2 / 2) - (lam + muz) / 2)

    def f(lam):
        return 2 * lam * np.hypot(mux, lam + muz) - ct(lam)

    lam = brentq(f, -2.0, 2.0, xtol=1e-16, rtol=1e-15, maxiter=500)
    return ct(lam), lam


def forces(p: Params, x, v, R, Omega, omega, vw, aero: bool = True, hub_wind=None):
    """Full model eqs. Uewind, Mewind: returns (U_e inertial, M_e body, per-rotor dict).

    ``hub_wind (4, 3)``: the wind at each rotor's hub (inertial; default ``vw`` at all four): rotor
    ``j``'s airspeed is taken in its own air, the body drag in the centre's ``vw``."""
    Fb = np.zeros(3)
    M = np.zeros(3)
    rows = []
    hubs = np.broadcast_to(vw, (4, 3)) if hub_wind is None else np.asarray(hub_wind)
    for j, r in enumerate(p.rotors):
        sgn = (-1.0) ** j  # (-1)^(j+1) with j counted from 1
        if not aero:
            T = p.CT_prime * omega[j] ** 2
            Q = p.C_TQ * T
            d = -E3
            flap = np.zeros(3)
            ct, lam = p.hover()
            alpha = 0.0
        else:
            u = R.T @ (hubs[j] - v) - np.cross(Omega, r)  # eq. vrel (docs/model.md section 2), at hub j
            uh = np.hypot(u[0], u[1])
            V = omega[j] * p.rp
            mux, muz = uh / V, u[2] / V
            ct, lam = inflow(p, mux, muz)
            T = ct * p.rho * p.Ap * V**2  # eq. Twind, A_p = pi r_p^2
            cq = ct * (lam + muz) + p.CD0 * p.s / 8 * (1 + 3 * mux**2)  # eq. CQ
            Q = cq * p.rho * p.Ap * p.rp * V**2  # eq. Qwind
            alpha = p.C_alpha * uh  # eq. alpha
            if uh > 0:
                d = np.array([np.sin(alpha) * u[0] / uh, np.sin(alpha) * u[1] / uh, -np.cos(alpha)])
                n = np.cross(d, E3)
                flap = p.Nb / 2 * p.K_beta * alpha * n / np.linalg.norm(n)
            else:
                d = -E3
                flap = np.zeros(3)
        Fb += T * d
        M += np.cross(r, T * d) + sgn * Q * d + flap
        rows.append({"T": T, "Q": Q, "C_T": ct, "lambda": lam, "alpha": alpha})
    D = -p.C_d * np.linalg.norm(v - vw) * (v - vw) if aero else np.zeros(3)
    U = p.m * p.g * E3 + D + R @ Fb
    return U, M, rows


def simplified(p: Params, R, omega):
    """Controller's model eqs. E3, E4: (U'_e, M'_e)."""
    T = p.CT_prime * np.asarray(omega) ** 2
    U = p.m * p.g * E3 - T.sum() * R @ E3
    M = np.zeros(3)
    for j, r in enumerate(p.rotors):
        M += -np.cross(r, T[j] * E3) - (-1.0) ** j * p.C_TQ * T[j] * E3
    return U, M


def rhs(p: Params, omega, vw, aero: bool = True):
    """f(t, y) for solve_ivp with y = [x, v, R (row-major), Omega]."""

    def f(t, y):
        x, v, R, W = y[:3], y[3:6], y[6:15].reshape(3, 3), y[15:]
        U, M, _ = forces(p, x, v, R, W, omega, vw, aero)
        dW = np.linalg.solve(p.J, M - np.cross(W, p.J @ W))
        return np.concatenate([v, U / p.m, (R @ hat(W)).ravel(), dW])

    return f
