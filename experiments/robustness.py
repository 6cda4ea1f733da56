"""The robustness grid of docs/results.md ("Robust where the baseline flies"; issue 11).

    python experiments/robustness.py [--out results/robustness] [--workers 2] [--seeds 3] [--quick]

Cells: vehicle mass 0.7x, 1x, 1.3x of the paper vehicle (the controller knows the mass: gains
per kg) x mean wind {0, 4, 8, 11, 14} m/s x Dryden turbulence {none, light, moderate, severe} x
trajectory {figure8, helix, fast_circle}; 3 turbulence seeds per cell, flown as one batch, for
the geometric and the adaptive controller (defaults otherwise: compiled backend, 25 s, metrics
after 5 s). Each cell is the composed Hydra config (conf/) with its overrides, so a cell is
reproduced by ``quadnn-fly`` with the same overrides. Writes ``robustness.parquet`` (one row per
controller, cell and seed) and prints the summary and the cells the adaptive controller loses.

    python experiments/robustness.py --model-error [--out results/robustness_model] [--workers 2] [--seeds 3]

The grid with the controller's model error on realistic sensing (issue 29): the Hydra sweep
``experiment=robustness_model`` (conf/experiment/robustness_model.yaml: every controller and
architecture of experiment=compare x conf/model_error/ {none, mass +-30 %, inertia +-30 %, thrust
coefficient -20 %, rotor 3 at 70 % from 10 s, +25 % payload at 10 s} x wind 0/8/12 m/s x
figure-eight and helix, outdoor sensing, Iris motors; resumed when re-run), collected into
``robustness_model.parquet``. Prints, for every controller against the geometric, cell by cell
(a cell: model error x wind x trajectory, its seeds flown), the cells where it diverges while the
geometric flies every seed and the cells where its mean RMSE exceeds the geometric's, each with
its cause; and writes ``robustness_model.png`` (docs/robustness_model.png is a copy).
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pandas as pd

MASSES = (0.7, 1.0, 1.3)
SPEEDS = (0.0, 4.0, 8.0, 11.0, 14.0)
TURBULENCE = ("none", "light", "moderate", "severe")
TRAJECTORIES = ("figure8", "helix", "fast_circle")
CONTROLLERS = ("geometric", "adaptive")


def cells(quick: bool) -> list[tuple]:
    if quick:  # the corners: lightest and heaviest, calm and strongest wind, none and severe
        return list(itertools.product((0.7, 1.3), (0.0, 14.0), ("none", "severe"), TRAJECTORIES))
    return list(itertools.product(MASSES, SPEEDS, TURBULENCE, TRAJECTORIES))


def fly_cell(job: tuple) -> list[dict]:
    """Both controllers on one cell, ``n_seeds`` seeds each: one row per controller and seed."""
    (mass, speed, turb, traj), n_seeds = job
    import torch
    from hydra import compose, initialize_config_dir

    from quadnn.conf import CONF_DIR
    from quadnn.config import build, register
    from quadnn.params import Vehicle
    from quadnn.simulation import fly

    torch.set_num_threads(1)
    register()  # the structured schema (config_schema) the configs extend
    rows = []
    for ctrl in CONTROLLERS:
        overrides = [
            f"controller={ctrl}", f"trajectory={traj}", "wind=turbulent", f"wind.speed={speed:g}",
            f"wind.turbulence={turb}", f"vehicle.m={Vehicle().m * mass:.6g}", "sim.backend=compiled", "sim.log_every=0",
        ]  # fmt: skip
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            cfg = compose("config", overrides=overrides)
        s = fly(build(cfg), batch=n_seeds, seeds=list(range(n_seeds))).summary
        for seed, r in zip(range(n_seeds), s.itertuples(), strict=True):
            rows.append(dict(mass=mass, speed=speed, turbulence=turb, trajectory=traj, controller=ctrl, seed=seed,
                             status=r.status, rmse_ex=r.rmse_ex, saturation_share=r.saturation_share))  # fmt: skip
    return rows


def per_cell(df: pd.DataFrame) -> pd.DataFrame:
    """One row per cell: each controller's mean RMSE over seeds and whether any seed diverged."""
    key = ["mass", "speed", "turbulence", "trajectory"]
    g = df.assign(div=df.status != "ok").groupby(key + ["controller"])
    out = pd.DataFrame({"rmse": g.rmse_ex.mean(), "div": g["div"].any()}).unstack("controller")
    out.columns = [f"{a}_{c}" for a, c in out.columns]
    return out


def summarise(df: pd.DataFrame) -> str:
    """Per cell: does either controller diverge (any seed), and is the adaptive's mean RMSE over
    seeds at most the geometric's (cells where both fly every seed)."""
    c = per_cell(df)
    both = ~c.div_geometric & ~c.div_adaptive
    wins = both & (c.rmse_adaptive <= c.rmse_geometric)
    ratio = c.rmse_adaptive / c.rmse_geometric
    lines = [
        f"cells: {len(c)}; geometric flies every seed in {int((~c.div_geometric).sum())}, "
        f"adaptive in {int((~c.div_adaptive).sum())}",
        f"adaptive diverges where the geometric flies: {int((c.div_adaptive & ~c.div_geometric).sum())} cells",
        f"adaptive RMSE <= geometric (mean over seeds, cells where both fly): {int(wins.sum())} of "
        f"{int(both.sum())} ({wins.sum() / max(both.sum(), 1):.1%})",
        f"ratio adaptive / geometric over those cells: median {ratio[both].median():.2f}, "
        f"min {ratio[both].min():.2f}, max {ratio[both].max():.2f}",
        "",
        "| mass | wind (m/s) | turbulence | trajectory | geometric (m) | adaptive (m) | ratio |",
        "|---|---|---|---|---|---|---|",
    ]
    for k, r in c[both & ~wins].iterrows():
        lines.append(
            f"| {k[0]:g}x | {k[1]:g} | {k[2]} | {k[3]} | {r.rmse_geometric:.3f} | {r.rmse_adaptive:.3f} | "
            f"{r.rmse_adaptive / r.rmse_geometric:.2f} |"
        )
    for k, r in c[c.div_adaptive & ~c.div_geometric].iterrows():
        lines.append(f"| {k[0]:g}x | {k[1]:g} | {k[2]} | {k[3]} | {r.rmse_geometric:.3f} | diverges | - |")
    return "\n".join(lines)


ERRORS = ("none", "mass_plus30", "mass_minus30", "inertia_plus30", "inertia_minus30", "thrust_minus20",
          "rotor_fault", "payload")  # fmt: skip
ERROR_LABELS = {"none": "none", "mass_plus30": "m +30 %", "mass_minus30": "m -30 %", "inertia_plus30": "J +30 %",
                "inertia_minus30": "J -30 %", "thrust_minus20": "C_T -20 %", "rotor_fault": "rotor 3 70 % @10 s",
                "payload": "payload +25 % @10 s"}  # fmt: skip
VARIANTS = ("geometric", "geometric_integral", "l1", "adaptive_mlp", "adaptive_deep", "adaptive_rbf", "adaptive_linear")
CELL = ["choice.model_error", "wind.speed", "trajectory.name"]


def _failed_before_event(c: pd.DataFrame) -> bool:
    """Whether a failed seed of the cell ``c`` stopped before its first timed event (a fault, a
    payload) acted: then the event was not its cause (``events_applied``: JSON, the times they act)."""
    first = c["events_applied"].map(lambda e: min((x["t"] for x in json.loads(e)), default=math.inf))
    return bool((c["failed"] & (c["t_end"] < first) & (first < math.inf)).any())


def model_error_cells(df: pd.DataFrame) -> pd.DataFrame:
    """One row per controller and cell (model error x wind x trajectory): mean RMSE over the seeds
    when every seed is ``ok`` (else NaN), whether any seed diverged, the first failing seed's reason,
    the mean saturation share and the EKF's median position error."""
    d = df.assign(failed=df["status"] != "ok")
    g = d.groupby(["choice.variant", *CELL])
    out = pd.DataFrame({
        "rmse": g["rmse_ex"].mean(), "div": g["failed"].any(), "saturation": g["saturation_share"].mean(),
        "est_mm": 1000 * g["est_rmse_x"].median(),
        "reason": g.apply(lambda c: next((f"seed {r.seed}: {r.reason}" for r in c.itertuples() if r.failed), ""),
                          include_groups=False),
        "before_event": g.apply(_failed_before_event, include_groups=False),
    })  # fmt: skip
    out.loc[out["div"], "rmse"] = float("nan")
    return out


def cause(c: pd.DataFrame, v: str, cell: tuple, lost: str) -> str:
    """Why ``v`` loses ``cell`` against the geometric: the failure or the RMSE ratio, whether it loses
    the same wind and trajectory without model error too (then the model error is not the cause),
    and the rotor saturation of both."""
    me, wind, traj = cell
    r, geo = c.loc[(v, *cell)], c.loc[("geometric", *cell)]
    ref = c.loc[(v, "none", wind, traj)]
    ref_geo = c.loc[("geometric", "none", wind, traj)]
    if lost == "div":
        why = f"diverges ({r.reason[:90]})"
        also = (" (the reference cell)" if me == "none"
                else " also without model error" if ref["div"] else " only with this model error")  # fmt: skip
        if r.before_event:
            also += ", before its event acted"
    else:
        why = f"RMSE {r.rmse:.3f} vs {geo.rmse:.3f} m ({r.rmse / geo.rmse:.2f}x)"
        also = (" (the reference cell)" if me == "none"
                else " also without model error" if (not ref["div"] and not ref_geo["div"] and ref.rmse > ref_geo.rmse)
                else " only with this model error")  # fmt: skip
    return f"{why};{also}; rotors saturated {r.saturation:.0%} of periods (geometric {geo.saturation:.0%})"


def present(c: pd.DataFrame) -> tuple[list[str], list[str]]:
    """The controllers (the geometric first) and model errors flown in ``c``, in the order of the tables."""
    v, e = set(c.index.get_level_values(0)), set(c.index.get_level_values(1))
    if "geometric" not in v:
        raise SystemExit("robustness --model-error: the geometric controller (the reference) was not flown")
    return [x for x in VARIANTS if x in v], [x for x in ERRORS if x in e]


def model_error_summary(df: pd.DataFrame) -> str:
    """The claim "never diverges where the geometric flies, and at most its RMSE", cell by cell for
    every controller, the per-error mean RMSE table and the lost cells with their causes."""
    c = model_error_cells(df)
    cells = sorted({k[1:] for k in c.index})
    variants, errors = present(c)
    lines = ["| controller | cells flown (every seed) | diverges where the geometric flies (also without "
             "model error) | RMSE <= geometric (cells both fly) | median ratio to geometric |",
             "|---|---|---|---|---|"]  # fmt: skip
    lost: list[str] = []
    for v in variants[1:]:
        div_lost = [k for k in cells if c.loc[(v, *k), "div"] and not c.loc[("geometric", *k), "div"]]
        both = [k for k in cells if not c.loc[(v, *k), "div"] and not c.loc[("geometric", *k), "div"]]
        worse = [k for k in both if c.loc[(v, *k), "rmse"] > c.loc[("geometric", *k), "rmse"]]
        ratio = pd.Series([c.loc[(v, *k), "rmse"] / c.loc[("geometric", *k), "rmse"] for k in both], dtype=float)
        flown = sum(not c.loc[(v, *k), "div"] for k in cells)
        also = sum(bool(c.loc[(v, "none", k[1], k[2]), "div"]) for k in div_lost)
        lines.append(f"| {v} | {flown} of {len(cells)} | {len(div_lost)} ({also}) | "
                     f"{len(both) - len(worse)} of {len(both)} | {ratio.median():.2f} |")  # fmt: skip
        for k, kind in [(k, "div") for k in div_lost] + [(k, "rmse") for k in worse]:
            lost.append(f"- {v}, {ERROR_LABELS[k[0]]}, {k[1]:g} m/s, {k[2]}: {cause(c, v, k, kind)}")
    geo_div = [k for k in cells if c.loc[("geometric", *k), "div"]]
    lines += [
        "",
        f"The geometric diverges in {len(geo_div)} of {len(cells)} cells"
        + (": " + "; ".join(f"{ERROR_LABELS[k[0]]} {k[1]:g} m/s {k[2]}" for k in geo_div) if geo_div else "."),
    ]
    lines += [
        "",
        "Mean position RMSE after 5 s (m) over winds, trajectories and seeds; (n div): cells with a "
        "diverged seed, left out of the mean",
        "",
        "| controller | " + " | ".join(ERROR_LABELS[e] for e in errors) + " |",
        "|---|" + "---|" * len(errors),
    ]
    for v in variants:
        row = []
        for e in errors:
            s = c.loc[v].xs(e, level="choice.model_error")
            n = int(s["div"].sum())
            row.append((f"{s['rmse'].mean():.3f}" if n < len(s) else "-") + (f" ({n} div)" if n else ""))
        lines.append(f"| {v} | " + " | ".join(row) + " |")
    lines += ["", f"Lost cells ({len(lost)}), against the geometric:", *lost]
    return "\n".join(lines)


def model_error_figure(df: pd.DataFrame, path: Path) -> None:
    """Median over the cells of each model error of the RMSE ratio to the geometric, per controller; a
    cell the controller diverges in while the geometric flies is counted (and drawn as the count)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    c = model_error_cells(df)
    variants, errors = present(c)
    ratio = np.full((len(variants) - 1, len(errors)), np.nan)
    ndiv = np.zeros_like(ratio, dtype=int)
    for i, v in enumerate(variants[1:]):
        for j, e in enumerate(errors):
            mine, geo = c.loc[v].xs(e, level="choice.model_error"), c.loc["geometric"].xs(e, level="choice.model_error")
            ratio[i, j] = float((mine["rmse"] / geo["rmse"]).median())
            ndiv[i, j] = int((mine["div"] & ~geo["div"]).sum())
    fig, ax = plt.subplots(figsize=(11, 4.2))
    im = ax.imshow(np.log2(ratio), cmap="RdBu_r", vmin=-3, vmax=3, aspect="auto")
    for i in range(ratio.shape[0]):
        for j in range(ratio.shape[1]):
            txt = f"{ratio[i, j]:.2f}" + (f"\n{ndiv[i, j]} div" if ndiv[i, j] else "")
            dark = abs(np.log2(ratio[i, j])) > 2 if np.isfinite(ratio[i, j]) else False
            ax.text(j, i, txt, ha="center", va="center", fontsize=8, color="white" if dark else "black")
    ax.set_xticks(range(len(errors)), [ERROR_LABELS[e] for e in errors], rotation=20, fontsize=8)
    ax.set_yticks(range(len(variants) - 1), variants[1:])
    ax.set_title("RMSE / geometric's (median over wind 0/8/12 m/s x figure-eight, helix; 3 seeds), outdoor "
                 "sensing, Iris motors; 'div': cells lost by divergence", fontsize=9)  # fmt: skip
    fig.colorbar(im, ax=ax, label="log2 ratio (blue: better than the geometric)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def model_error_main(out: Path, workers: int, seeds: int) -> int:
    from scan import hydra_sweep

    from quadnn.results import write_atomic

    t0 = time.perf_counter()
    df = hydra_sweep("robustness_model", out, workers, f"sim.seed=range(0,{seeds})")
    write_atomic(df, out / "robustness_model.parquet")
    model_error_figure(df, out / "robustness_model.png")
    print(model_error_summary(df))
    print(f"\n{int((df['status'] == 'ok').sum())} of {len(df)} jobs ok; wrote {out / 'robustness_model.parquet'} and "
          f"{out / 'robustness_model.png'} ({time.perf_counter() - t0:.0f} s)")  # fmt: skip
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=None, help="default results/robustness (or _model)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="the 24 corner cells only")
    ap.add_argument("--model-error", action="store_true", help="the grid with the controller's model error (issue 29)")
    args = ap.parse_args()
    if args.model_error:
        out = args.out or Path("results/robustness_model")
        out.mkdir(parents=True, exist_ok=True)
        return model_error_main(out, args.workers, args.seeds)
    args.out = args.out or Path("results/robustness")
    jobs = [(c, args.seeds) for c in cells(args.quick)]
    t0 = time.perf_counter()
    rows = fly_cell(jobs[0])  # here first: it compiles both control periods into the cache for the workers
    with ProcessPoolExecutor(args.workers) as pool:
        for i, r in enumerate(pool.map(fly_cell, jobs[1:]), 2):
            rows += r
            if i % 10 == 0 or i == len(jobs):
                print(f"robustness: {i}/{len(jobs)} cells, {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    df = pd.DataFrame(rows)
    args.out.mkdir(parents=True, exist_ok=True)
    df.to_parquet(args.out / "robustness.parquet")
    print(summarise(df))
    print(f"\nresults: {args.out / 'robustness.parquet'} ({time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
