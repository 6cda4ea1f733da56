"""Figures from the result tables (analysis reads only the tables)."""

from __future__ import annotations

import functools
import os
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

if TYPE_CHECKING:
    from matplotlib.figure import Figure

AX = ("1", "2", "3")


@functools.cache
def _pyplot() -> ModuleType:
    """matplotlib's pyplot on the Agg backend, imported with the first figure: ~0.45 s of start-up
    that a sweep job (``figures: false``, every experiment's default) and ``quadnn-collect
    --help`` never pay."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _norm(ts: pd.DataFrame, stem: str) -> np.ndarray:
    return np.sqrt(sum(ts[f"{stem}_{i}"] ** 2 for i in AX))


def flight_figures(ts: pd.DataFrame, out: Path, title: str = "") -> list[Path]:
    """Per-run figures for vehicle 0: tracking, errors, disturbances, weights, rotors, wind."""
    out.mkdir(parents=True, exist_ok=True)
    ts = ts[ts["vehicle"] == ts["vehicle"].min()]
    paths = [_position(ts, out, title), _disturbance(ts, out, title)]
    weights = _weights(ts, out, title)
    return paths + ([weights] if weights else []) + [_rotors_wind(ts, out, title)]


def _position(ts: pd.DataFrame, out: Path, title: str) -> Path:
    """Position against the reference, and the error norms."""
    t = ts["t"]
    fig, axs = _pyplot().subplots(3, 1, figsize=(8, 7), sharex=True)
    for i, ax in zip(AX, axs, strict=True):
        ax.plot(t, ts[f"xd_{i}"], "k--", lw=1, label="reference")
        ax.plot(t, ts[f"x_{i}"], lw=1.2, label="vehicle")
        ax.set_ylabel(f"x_{i} [m]")
    axs[0].legend(loc="upper right")
    axs[0].set_title(f"{title} position vs reference (e3 down)")
    axs[-1].set_xlabel("t [s]")
    path = _save(fig, out / "position.png")

    fig, axs = _pyplot().subplots(2, 1, figsize=(8, 5), sharex=True)
    axs[0].plot(t, _norm(ts, "ex"))
    axs[0].set_ylabel("|e_x| [m]")
    axs[1].plot(t, _norm(ts, "eR"))
    axs[1].set_ylabel("|e_R|")
    axs[1].set_xlabel("t [s]")
    axs[0].set_title(f"{title} tracking errors")
    _save(fig, out / "errors.png")
    return path


def _disturbance(ts: pd.DataFrame, out: Path, title: str) -> Path:
    """True (plant) against estimated disturbances, per axis."""
    t = ts["t"]
    fig, axs = _pyplot().subplots(2, 3, figsize=(11, 5), sharex=True)
    for row, (stem, unit) in enumerate((("Delta1", "N"), ("Delta2", "N m"))):
        for col, i in enumerate(AX):
            ax = axs[row, col]
            ax.plot(t, ts[f"{stem}_{i}"], lw=0.8, label="true (plant)")
            ax.plot(t, ts[f"{stem}_bar_{i}"], lw=1.2, label="network estimate")
            ax.set_title(f"{stem}_{i} [{unit}]", fontsize=9)
    axs[0, 0].legend(fontsize=8)
    for ax in axs[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"{title} true vs estimated disturbance")
    return _save(fig, out / "disturbance.png")


def _weights(ts: pd.DataFrame, out: Path, title: str) -> Path | None:
    """The norm of every adapted weight (columns ``norm_*``, named by the approximators); None without any."""
    norms = [c for c in ts.columns if c.startswith("norm_")]
    if not norms:
        return None
    fig, ax = _pyplot().subplots(figsize=(8, 3.5))
    for c in norms:
        ax.plot(ts["t"], ts[c], label=f"||{c[5:]}||")
    ax.set_xlabel("t [s]")
    ax.set_title(f"{title} network weight norms")
    ax.legend()
    return _save(fig, out / "weights.png")


def _rotors_wind(ts: pd.DataFrame, out: Path, title: str) -> Path:
    t = ts["t"]
    fig, axs = _pyplot().subplots(2, 1, figsize=(8, 5), sharex=True)
    for j in ("1", "2", "3", "4"):
        axs[0].plot(t, ts[f"omega_{j}"], lw=0.8, label=f"rotor {j}")
    axs[0].set_ylabel("omega [rad/s]")
    axs[0].legend(ncol=4, fontsize=8)
    for i in AX:
        axs[1].plot(t, ts[f"vw_{i}"], lw=0.8, label=f"v_w,{i}")
    axs[1].set_ylabel("wind [m/s]")
    axs[1].set_xlabel("t [s]")
    axs[1].legend(ncol=3, fontsize=8)
    axs[0].set_title(f"{title} rotor speeds and wind")
    return _save(fig, out / "rotors_wind.png")


def comparison_figures(runs: dict[str, pd.DataFrame], out: Path, transient: float = 5.0) -> list[Path]:
    """Controllers side by side on one scenario: ground track and position-error norm."""
    out.mkdir(parents=True, exist_ok=True)
    fig, axs = _pyplot().subplots(1, 2, figsize=(12, 4.5))
    first = next(iter(runs.values()))
    axs[0].plot(first["xd_1"], first["xd_2"], "k--", lw=1, label="reference")
    for name, ts in runs.items():
        axs[0].plot(ts["x_1"], ts["x_2"], lw=1, label=name)
        axs[1].plot(ts["t"], _norm(ts, "ex"), lw=1, label=name)
    axs[0].set_xlabel("x_1 [m]")
    axs[0].set_ylabel("x_2 [m]")
    axs[0].axis("equal")
    axs[0].legend()
    axs[0].set_title("ground track")
    axs[1].axvline(transient, color="grey", ls=":", lw=1)
    axs[1].set_xlabel("t [s]")
    axs[1].set_ylabel("|e_x| [m]")
    axs[1].set_title("position error")
    axs[1].legend()
    return [_save(fig, out / "comparison.png")]


def rmse_vs_wind(
    results: pd.DataFrame, out: Path, by: str = "controller.name", x: str = "wind.speed", panel: str | None = None,
    name: str = "rmse_vs_wind.png",
) -> Path:  # fmt: skip
    """Position RMSE after the transient against mean wind speed, one line per ``by``, band = min..max
    over seeds; one panel per value of ``panel`` (e.g. the trajectory) if given."""
    out.mkdir(parents=True, exist_ok=True)
    ok = results[results["status"] == "ok"]
    panels = sorted(ok[panel].unique()) if panel else [None]
    fig, axes = _pyplot().subplots(1, len(panels), figsize=(6.5 * len(panels), 4.5), squeeze=False, sharey=True)
    for ax, pv in zip(axes[0], panels, strict=True):
        sub = ok if pv is None else ok[ok[panel] == pv]
        for key, grp in sub.groupby(by, sort=False):
            stats = grp.groupby(x)["rmse_ex"].agg(["mean", "min", "max"]).sort_index()
            ax.plot(stats.index, stats["mean"], marker="o", label=str(key))
            ax.fill_between(stats.index, stats["min"], stats["max"], alpha=0.2)
        ax.set_xlabel(x + " [m/s]")
        ax.set_title(("" if pv is None else f"{pv}: ") + "mean over seeds, band = min..max")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("position RMSE after transient [m]")
    if panel and len(ok):
        axes[0][0].set_yscale("log")  # controllers an order of magnitude apart
    axes[0][-1].legend(title=by, fontsize=8)
    return _save(fig, out / name)


def _save(fig: Figure, path: Path) -> Path:
    """Save through a temporary name and a rename (never half a PNG)."""
    fig.tight_layout()
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    fig.savefig(tmp, dpi=110)
    _pyplot().close(fig)
    os.replace(tmp, path)
    return path
