"""The paper's stability proposition (Prop. 2 and its appendix) evaluated for a run.

    python -m quadnn.stability [overrides ...]       # the table for a composed config

:func:`conditions` computes, from the run's gains, vehicle, network bounds and trajectory, and from
the constants the proposition takes as given (:class:`Assumptions`), every quantity of the proof:
the bounds on ``c1`` (eq. c10) and ``c2`` (eq. c20), the matrices ``M11 .. M22`` (positive
definite under those bounds), ``N1 .. N3`` (eqs. N1-N3, whose positive definiteness the
proposition requires) and, when they are, the ultimate bound ``C5 / nu`` of eq. D.

The network bounds are the projection bounds ``W_max``, ``V_max`` (the ideal weights must lie inside
them, so they bound ``W_M``, ``V_M``), ``Z_M = sqrt(W_M^2 + V_M^2)``; ``B1`` (eq.
acceleration_bound) is ``m g + m max|x_d''| + W_M1 sqrt(N2 + 1)`` (sigmoid units are at most 1).

Choices written down: the proof's ``psi_2`` (in ``N2'``, ``N3'``) is read as ``psi_1``, and the
``C_{2_1}`` of ``C_{5_2}`` as ``C_{1_2}`` (typos by the pattern of ``C_{5_1}``). The sufficient
conditions N1-N3 are conservative by orders of magnitude for the default network bounds (the
table in docs/results.md shows by how much), so a run that fails them is reported, not refused;
a run that violates eq. c10 or c20 is refused before it flies unless ``stability.override=true``.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from quadnn.ranges import ConfigError, check_fields, num

if TYPE_CHECKING:  # quadnn.config imports this module
    from quadnn.config import Run


@dataclass(frozen=True)
class Assumptions:
    """The constants Prop. 2 takes as given (config group ``stability``); defaults are stated
    choices, not derived. ``override`` flies a run that violates eq. c10 or c20."""

    psi1: float = num(0.1, ge=0, lt=1)  # Psi(R(0), R_c(0)) <= psi1 < 1 (eq. Psi0): beta = sqrt(psi1 (2 - psi1))
    ex_max: float = num(1.0, gt=0)  # m, ||e_x|| <= ex_max along the flight
    eps1: float = num(0.5, ge=0)  # N, the position network's approximation error bound
    eps2: float = num(0.05, ge=0)  # N m, the attitude network's
    E_max: float = num(0.5, ge=0)  # rad, ||E(R)|| bound (the attitude network's Euler-angle input)
    B4: float = num(2.0, ge=0)  # rad/s, ||Omega_c|| bound
    override: bool = False  # fly even if eq. c10 or c20 is violated

    def validate(self, prefix: str = "stability") -> None:

        check_fields(self, prefix)
        if not 0 <= self.psi1 < 1:
            raise ConfigError(f"{prefix}.psi1 = {self.psi1!r}: must be in [0, 1) (eq. Psi0)")


@dataclass(frozen=True)
class Row:
    name: str
    value: float
    bound: str
    ok: bool | None  # None: not a condition (a derived quantity)


def _min_eig(M: np.ndarray) -> float:
    return float(np.linalg.eigvalsh(M).min())


def _max_eig(M: np.ndarray) -> float:
    return float(np.linalg.eigvalsh(M).max())


def _trajectory_bounds(traj: Callable, duration: float) -> tuple[float, float, float]:
    """max ||x_d||, ||x_d'||, ||x_d''|| over 201 times of the flight."""
    xs = [traj(duration * k / 200)[0] for k in range(201)]
    x = np.array([[float(np.linalg.norm(np.asarray(j[i]))) for i in range(3)] for j in xs])
    return float(x[:, 0].max()), float(x[:, 1].max()), float(x[:, 2].max())


def conditions(run: Run, a: Assumptions | None = None) -> list[Row]:
    """Every condition and constant of Prop. 2 for ``run`` (adaptive controller, mlp networks)."""
    a = a or Assumptions()
    v, g = run.vehicle, run.controller.gains
    m, grav = v.m, v.g
    kx, kv, kR, kW = g.kx_per_kg * m, g.kv_per_kg * m, g.kR, g.kOmega
    lm, lM = min(v.J), max(v.J)
    p1, p2 = run.networks.position, run.networks.attitude
    c1, c2 = p1.c, p2.c
    xd_max, vd_max, ad_max = _trajectory_bounds(run.trajectory, run.sim.duration)
    beta = math.sqrt(a.psi1 * (2 - a.psi1))
    WM1, VM1, WM2, VM2 = p1.W_max, p1.V_max, p2.W_max, p2.V_max
    ZM1, ZM2 = math.hypot(WM1, VM1), math.hypot(WM2, VM2)
    B1 = m * grav + m * ad_max + WM1 * math.sqrt(p1.hidden + 1)
    C11, C21 = 2 * WM1 + a.eps1, 0.25 * (VM1 + WM1)
    C12, C22 = 2 * WM2 + a.eps2, 0.25 * (VM2 + WM2)
    C31, C32 = C21 * ZM1, C22 * ZM2
    C41, C42 = C21 * (1 + xd_max + vd_max), C22 * (1 + a.E_max + a.B4)
    kxb, kvb = kx * (1 - beta) - C31, kv * (1 - beta) - m * c1 - C31
    kxv = c1 * ((1 + beta) * kv + C31) + C31
    kWb = kW - c2 * lM - C32
    kRW = c2 * (kW + C32)
    k1, k2 = p1.kappa, p2.kappa
    N1 = np.array([[c1 * kxb / 2, -kxv / 2, -c1 * C41], [-kxv / 2, kvb / 2, -C41], [-c1 * C41, -C41, k1]])
    N2 = np.array([[c2 * kR / 2, -kRW, -c2 * C42], [-kRW, kWb, -C42], [-c2 * C42, -C42, k2]])
    b = B1 + kx * a.ex_max
    N3 = np.array([[c1 * kxb / 2, -kxv / 2, -c1 * B1], [-kxv / 2, c1 * kvb / 2, -b], [-c1 * B1, -b, c2 * kR / 2]])
    c1_max = math.sqrt(kx / m)
    c2_max = min(math.sqrt(kR * lm) / lM, math.sqrt(2 * kR / (lM * (2 - a.psi1))))
    rows = [
        Row("c1 (eq. c10)", c1, f"< sqrt(k_x/m) = {c1_max:.4g}", c1 < c1_max),
        Row("c2 (eq. c20)", c2, f"< {c2_max:.4g}", c2 < c2_max),
        Row("beta", beta, "sqrt(psi1 (2 - psi1)) < 1", beta < 1),
        Row("B1 (N)", B1, "m g + m max norm(x_d'') + W_M1 sqrt(N2 + 1)", None),
        Row("C3_1 = C2_1 Z_M1", C31, f"< k_x (1 - beta) = {kx * (1 - beta):.4g} for k_x_beta > 0", kxb > 0),
        Row("k_v_beta", kvb, "> 0", kvb > 0),
        Row("k_Omega_beta", kWb, "> 0", kWb > 0),
    ]
    mins = {name: _min_eig(M) for name, M in (("N1", N1), ("N2", N2), ("N3", N3))}
    rows += [Row(f"lambda_min({n}) (eq. {n})", val, "> 0", val > 0) for n, val in mins.items()]
    if all(val > 0 for val in mins.values()):
        N1p = np.diag([c2 * kR / 2, m / 2, 1 / min(p1.gamma_w, p1.gamma_v)])
        N1p[0, 1] = N1p[1, 0] = m * c1
        N2p = np.diag([1 / (2 - a.psi1), lM, 1 / min(p2.gamma_w, p2.gamma_v)])
        N2p[0, 1] = N2p[1, 0] = c2 * lM
        N3p = np.diag([kx / 2, m / 2, 1 / (2 - a.psi1)])
        nu = min(mins["N1"] / _max_eig(N1p), mins["N2"] / _max_eig(N2p), mins["N3"] / _max_eig(N3p))
        C5 = (c1 * C11**2 / (2 * kxb) + C11**2 / (2 * kvb) + k1 * ZM1**2 / 2
              + c2 * C12**2 / (2 * kR) + C12**2 / (2 * kWb) + k2 * ZM2**2 / 2)  # fmt: skip
        rows.append(Row("ultimate bound sqrt(C5/nu) (eq. D)", math.sqrt(C5 / nu), "on the joint error norm", None))
    return rows


def certified(rows: list[Row]) -> bool:
    """All conditions of Prop. 2 hold."""
    return all(r.ok for r in rows if r.ok is not None)


def check(run: Run, a: Assumptions | None = None) -> list[Row]:
    """The rows for an adaptive run; ConfigError if eq. c10 or c20 fails and ``a.override`` is false."""
    a = a or Assumptions()
    rows = conditions(run, a)
    keys = {"c1 (eq. c10)": "network.position.c", "c2 (eq. c20)": "network.attitude.c"}
    for r in rows:
        if r.name in keys and r.ok is False and not a.override:
            key = keys[r.name]
            raise ConfigError(
                f"{key} = {r.value:g}: violates {r.name[4:-1]} of the paper's stability proposition ({r.bound}); "
                "set stability.override=true to fly it anyway"
            )
    return rows


def applies(run: Run) -> str | None:
    """None if Prop. 2 covers the run's controller and networks, else why not."""
    if run.controller.name != "adaptive":
        return f"controller {run.controller.name!r}: Prop. 2 is about the adaptive controller"
    for slot in ("position", "attitude"):
        p = getattr(run.networks, slot)
        if p.architecture != "mlp" or p.activation != "sigmoid":
            what = f"{p.architecture}, {getattr(p, 'activation', '-')}"
            return f"network.{slot}: Prop. 2 covers the paper's sigmoid mlp ({what})"
    return None


def summary(run: Run) -> str:
    """One line for the run's log: covered or not, certified or which conditions fail."""
    why = applies(run)
    if why:
        return f"stability (Prop. 2): not covered ({why})"
    rows = list(run.stability) or conditions(run, run.cfg.stability)  # build() computed them once
    if certified(rows):
        bound = rows[-1].value
        return f"stability (Prop. 2): certified, ultimate bound {bound:.3g} (python -m quadnn.stability)"
    failed = ", ".join(r.name.split(" (")[0] for r in rows if r.ok is False)
    return f"stability (Prop. 2): not certified: {failed} fail (python -m quadnn.stability)"


def table(rows: list[Row]) -> str:
    """Markdown table of the rows."""
    lines = ["| quantity | value | condition | holds |", "|---|---|---|---|"]
    for r in rows:
        mark = "" if r.ok is None else ("yes" if r.ok else "**no**")
        lines.append(f"| {r.name} | {r.value:.4g} | {r.bound} | {mark} |")
    return "\n".join(lines)


# python -m quadnn.stability [overrides]: the CLI sits above quadnn.config, which imports this module
if __name__ == "__main__":
    from quadnn.apps.stability import main

    sys.exit(main())
