"""The position network's adaptation-gain scan of docs/choices.md.

    python experiments/gain_scan.py [--gamma-w 2,4,8,16] [--kappa 0.01,0.001]

Paper scenario (figure-eight, light turbulence, cross gust, 25 s), compiled backend, three
turbulence seeds flown as one batch per cell; prints the mean position RMSE after 5 s at 4, 8 and
12 m/s, or ``div`` when a seed diverged.
"""

from __future__ import annotations

import torch
from scan import gain_grid, header, row

from quadnn.params import NetworksParams


def main() -> None:
    grid = gain_grid(__doc__, gamma_w="2,4,8,16", kappa="0.01,0.001")
    torch.set_num_threads(1)
    print(header("gamma_w, kappa"))
    for gw, k in grid:
        print(row(f"{gw:g}, {k:g}", network=NetworksParams(position={"gamma_w": gw, "kappa": k})), flush=True)


if __name__ == "__main__":
    main()
