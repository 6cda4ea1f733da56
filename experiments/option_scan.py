"""Scan one controller option on the paper scenario (the baseline-gain tables of docs/choices.md).

    python experiments/option_scan.py geometric_integral ki_x_per_kg 1,2,4,8
    python experiments/option_scan.py l1 bandwidth_force 5,10,20,40 [--also bandwidth_moment]

Paper scenario (figure-eight, light turbulence, cross gust, 25 s), compiled backend, three
turbulence seeds flown as one batch per cell; prints the mean position RMSE after 5 s at 4, 8 and
12 m/s (``div`` when a seed diverged). ``--also KEY`` sets KEY to the same value in each cell.
"""

from __future__ import annotations

import argparse

import torch
from scan import header, row

from quadnn.params import ControllerParams


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("controller")
    ap.add_argument("option")
    ap.add_argument("values")
    ap.add_argument("--also", action="append", default=[], help="another option set to the same value")
    args = ap.parse_args()
    torch.set_num_threads(1)
    keys = [args.option, *args.also]
    print(header(", ".join(keys)))
    for value in map(float, args.values.split(",")):
        ctrl = ControllerParams(name=args.controller, options={k: value for k in keys})
        print(row(f"{value:g}", controller=ctrl), flush=True)


if __name__ == "__main__":
    main()
