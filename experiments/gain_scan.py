"""The position network's adaptation-gain scan of the README ("Choices written down").

    python experiments/gain_scan.py [--gamma-w 2,4,8,16] [--kappa 0.01,0.001]

Paper scenario (figure-eight, light turbulence, cross gust, 25 s), compiled backend, three
turbulence seeds flown as one batch per cell; prints the mean position RMSE after 5 s at 4, 8 and
12 m/s, or ``div`` when a seed diverged.
"""

from __future__ import annotations

import argparse
import itertools

import torch

from quadnn.config import Config, GustConf, TrajectoryConf, WindConf, build
from quadnn.params import NetworksParams, SimParams
from quadnn.simulation import fly


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gamma-w", default="2,4,8,16")
    ap.add_argument("--kappa", default="0.01,0.001")
    args = ap.parse_args()
    torch.set_num_threads(1)
    sim = SimParams(duration=25, transient=5, log_every=0, backend="compiled")
    traj = TrajectoryConf("figure8", {"center": [0, 0, -2], "size": 2.0, "period": 10.0})
    print("| gamma_w, kappa | 4 m/s | 8 m/s | 12 m/s |\n|---|---|---|---|")
    for gw, k in itertools.product(map(float, args.gamma_w.split(",")), map(float, args.kappa.split(","))):
        row = []
        for speed in (4.0, 8.0, 12.0):
            cfg = Config(
                wind=WindConf(speed=speed, turbulence="light", gust=GustConf()), trajectory=traj, sim=sim,
                network=NetworksParams(position={"gamma_w": gw, "kappa": k}),
            )  # fmt: skip
            s = fly(build(cfg), batch=3, seeds=[0, 1, 2]).summary
            row.append(f"{s.rmse_ex.mean():.3f}" if (s.status == "ok").all() else "div")
        print(f"| {gw:g}, {k:g} | " + " | ".join(row) + " |", flush=True)


if __name__ == "__main__":
    main()
