"""quadnn and RotorPy's batched simulator side by side, in one sitting, on this machine.

    pip install -c constraints.txt -e '.[rotorpy]'     # optional (rotorpy[batched] 3.0.0); without it this skips
    python benchmarks/rotorpy_side_by_side.py [--batches 1,100,1000] [--duration 20]

RotorPy (``rotorpy.simulate.simulate_batch``): its batched multirotor (Hummingbird parameters,
RK4 at 100 Hz, its geometric SE(3) controller, a 1 m circle at 1 m height (10 s period), 8 m/s wind,
no collisions checked). quadnn: the paper scenario's figure-eight, adaptive controller on the
compiled backend at 500 Hz, no time series. The plants differ (RotorPy: thrust/drag
coefficients and rotor drag; quadnn: blade-element rotors with inflow, flapping and a hub spring),
so the comparison is of cost per simulated vehicle-second, not of equal work. Prints one table.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
import time


def rotorpy_rate(n: int, duration: float) -> float:
    """Vehicle-seconds simulated per wall second by RotorPy's batched simulator, ``n`` vehicles."""
    import numpy as np
    import torch
    from rotorpy.controllers.quadrotor_control import BatchedSE3Control
    from rotorpy.sensors.imu import BatchedImu
    from rotorpy.simulate import simulate_batch
    from rotorpy.vehicles.hummingbird_params import quad_params
    from rotorpy.vehicles.multirotor import BatchedMultirotor, BatchedMultirotorParams
    from rotorpy.wind.default_winds import BatchedConstantWind
    from rotorpy.world import World

    dev = torch.device("cpu")
    params = BatchedMultirotorParams([quad_params] * n, n, dev)
    hover = float(np.sqrt(quad_params["mass"] * 9.81 / (4 * quad_params["k_eta"])))
    x0 = {
        "x": torch.tensor([1.0, 0.0, 1.0], dtype=torch.double).repeat(n, 1),
        "v": torch.zeros(n, 3, dtype=torch.double),
        "q": torch.tensor([0, 0, 0, 1], dtype=torch.double).repeat(n, 1),
        "w": torch.zeros(n, 3, dtype=torch.double),
        "wind": torch.zeros(n, 3, dtype=torch.double),
        "rotor_speeds": torch.full((n, 4), hover, dtype=torch.double),
    }
    vehicles = BatchedMultirotor(params, n, x0, dev, integrator="rk4")
    ctrl = BatchedSE3Control(params, n, dev)
    traj = _Circle(n)
    t0 = time.perf_counter()
    simulate_batch(World.empty([-20, 20, -20, 20, -20, 20]), x0, vehicles, ctrl, traj, BatchedConstantWind(n, 8, 0, 0),
                   BatchedImu(n), [duration] * n, 0.01, 0.25, terminate=False, check_collisions=False)  # fmt: skip
    return n * duration / (time.perf_counter() - t0)


class _Circle:
    """A 1 m circle at 1 m height, 10 s period, as RotorPy's batched flat outputs (its own batched
    circle multiplies a numpy time array by a tensor in 3.0.0)."""

    def __init__(self, n: int) -> None:
        self.n = n

    def update(self, t: object) -> dict:
        import numpy as np
        import torch

        w = 2 * np.pi / 10.0
        tt = torch.as_tensor(np.broadcast_to(np.asarray(t, dtype=float), (self.n,)).copy(), dtype=torch.double)
        c, s_ = torch.cos(w * tt), torch.sin(w * tt)
        z = torch.zeros_like(tt)
        jets = [torch.stack([c, s_, z + 1.0], 1), torch.stack([-w * s_, w * c, z], 1),
                torch.stack([-w**2 * c, -w**2 * s_, z], 1), torch.stack([w**3 * s_, -w**3 * c, z], 1),
                torch.stack([w**4 * c, w**4 * s_, z], 1)]  # fmt: skip
        keys = ("x", "x_dot", "x_ddot", "x_dddot", "x_ddddot")
        return {**dict(zip(keys, jets, strict=True)), "yaw": z, "yaw_dot": z, "yaw_ddot": z}


def quadnn_rate(n: int, duration: float) -> float:
    """Vehicle-seconds per wall second for quadnn, paper scenario, compiled adaptive, no time series."""
    from quadnn.config import Config, GustConf, TrajectoryConf, WindConf, build
    from quadnn.params import SimParams
    from quadnn.period import BATCH_LAST_MIN
    from quadnn.simulation import fly

    cfg = Config(
        wind=WindConf(speed=8.0, turbulence="light", gust=GustConf()),
        trajectory=TrajectoryConf("figure8", {"center": [0, 0, -2], "size": 2.0, "period": 10.0}),
        sim=SimParams(duration=duration, transient=min(5.0, duration / 2), log_every=0, backend="compiled"),
    )
    run = build(cfg)
    warm = build(Config(sim=SimParams(duration=0.01, transient=0.0, log_every=0, backend="compiled")))
    fly(warm, batch=min(n, BATCH_LAST_MIN))  # builds (or loads) the artifact of this batch's layout, untimed
    t0 = time.perf_counter()
    fly(run, batch=n, workers=2 if n >= 100 else 1)
    return n * duration / (time.perf_counter() - t0)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--batches", default="1,100,1000")
    ap.add_argument("--duration", type=float, default=20.0)
    args = ap.parse_args()
    if importlib.util.find_spec("rotorpy") is None:
        print("RotorPy is not installed (pip install -c constraints.txt -e '.[rotorpy]'): skipped")
        return 0
    print(f"{'vehicles':>8} {'quadnn veh-s/s':>15} {'RotorPy veh-s/s':>16} {'quadnn / RotorPy':>17}")
    for n in (int(b) for b in args.batches.split(",")):
        q, r = quadnn_rate(n, args.duration), rotorpy_rate(n, args.duration)
        print(f"{n:>8d} {q:>15.1f} {r:>16.1f} {q / r:>17.2f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
