"""Scan one controller option on the paper scenario (the README's baseline-gain tables).

    python experiments/option_scan.py geometric_integral ki_x_per_kg 1,2,4,8
    python experiments/option_scan.py l1 bandwidth_force 5,10,20,40 [--also bandwidth_moment]

Paper scenario (figure-eight, light turbulence, cross gust, 25 s), compiled backend, three
turbulence seeds flown as one batch per cell; prints the mean position RMSE after 5 s at 4, 8 and
12 m/s (``div`` when a seed diverged). ``--also KEY`` sets KEY to the same value in each cell.
"""

from __future__ import annotations

import argparse

import torch

from quadnn.config import Config, GustConf, TrajectoryConf, WindConf, build
from quadnn.params import ControllerParams, SimParams
from quadnn.simulation import fly


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("controller")
    ap.add_argument("option")
    ap.add_argument("values")
    ap.add_argument("--also", action="append", default=[], help="another option set to the same value")
    args = ap.parse_args()
    torch.set_num_threads(1)
    sim = SimParams(duration=25, transient=5, log_every=0, backend="compiled")
    traj = TrajectoryConf("figure8", {"center": [0, 0, -2], "size": 2.0, "period": 10.0})
    keys = [args.option, *args.also]
    print(f"| {', '.join(keys)} | 4 m/s | 8 m/s | 12 m/s |\n|---|---|---|---|")
    for value in map(float, args.values.split(",")):
        row = []
        for speed in (4.0, 8.0, 12.0):
            cfg = Config(
                controller=ControllerParams(name=args.controller, options={k: value for k in keys}),
                wind=WindConf(speed=speed, turbulence="light", gust=GustConf()), trajectory=traj, sim=sim,
            )  # fmt: skip
            s = fly(build(cfg), batch=3, seeds=[0, 1, 2]).summary
            row.append(f"{s.rmse_ex.mean():.3f}" if (s.status == "ok").all() else "div")
        print(f"| {value:g} | " + " | ".join(row) + " |", flush=True)


if __name__ == "__main__":
    main()
