"""The attitude network's adaptation-gain scan of docs/choices.md.

    python experiments/attitude_scan.py [--gamma-w 0.01,0.3,1,2,5] [--kappa 0.1,0.01]

For each ``gamma_w`` (``gamma_v = gamma_w / 4``) and ``kappa`` of the attitude network: hover in a
constant 8 m/s wind for 40 s (the mean ``Delta2_bar`` over the last 10 s against the true
``Delta_2``, pitch axis), and the paper scenario (25 s, seed 0: RMS(``Delta2_bar - Delta_2``) /
RMS(``Delta_2``) and the position RMSE after 5 s). Compiled backend, the FMU plant.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import torch
from scan import gain_grid

from quadnn.config import Config, GustConf, WindConf, build
from quadnn.params import NetworksParams, SimParams
from quadnn.simulation import fly
from quadnn.trajectory import figure8, hover


def _fly(net: NetworksParams, trajectory, wind, duration: float) -> pd.DataFrame:
    run = build(Config(network=net, sim=SimParams(duration=duration, transient=5.0, backend="compiled")))
    run = dataclasses.replace(run, trajectory=trajectory, wind=wind.model())
    return fly(run).timeseries


def _relative_rms(ts: pd.DataFrame, name: str) -> float:
    true = ts[[f"{name}_{i}" for i in "123"]].to_numpy()
    est = ts[[f"{name}_bar_{i}" for i in "123"]].to_numpy()
    return float(np.sqrt(((est - true) ** 2).sum(1).mean() / (true**2).sum(1).mean()))


def main() -> None:
    grid = gain_grid(__doc__, gamma_w="0.01,0.3,1,2,5", kappa="0.1,0.01")
    torch.set_num_threads(1)
    print("| attitude gamma_w, kappa | hover: Delta2_bar / Delta_2 - 1 | paper: RMS ratio | paper: position RMSE (m) |")
    print("|---|---|---|---|")
    for gw, k in grid:
        net = NetworksParams(attitude={"gamma_w": gw, "gamma_v": gw / 4, "kappa": k})
        ts = _fly(net, hover((0, 0, -2)), WindConf(speed=8.0), 40.0)
        last = ts[ts.t >= 30.0]
        err = last["Delta2_bar_2"].mean() / last["Delta2_2"].mean() - 1
        eight = figure8(center=(0, 0, -2), size=2.0, period=10.0)
        ts = _fly(net, eight, WindConf(speed=8.0, turbulence="light", gust=GustConf()), 25.0)
        ts = ts[ts.t >= 5.0]
        rmse = float(np.sqrt((ts[["ex_1", "ex_2", "ex_3"]].to_numpy() ** 2).sum(1).mean()))
        print(f"| {gw:g}, {k:g} | {err:+.1%} | {_relative_rms(ts, 'Delta2'):.2f} | {rmse:.4f} |", flush=True)


if __name__ == "__main__":
    main()
