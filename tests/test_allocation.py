"""Allocation under saturation: give up yaw first, then roll/pitch, keep thrust (vs the per-rotor clip)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from flights import make_run
from quadnn.allocation import Allocator, rotor_positions
from quadnn.params import SimParams, Vehicle
from quadnn.simulation import fly
from quadnn.trajectory import hover
from quadnn.wind import make_wind

CT, CTQ = 1.37e-5, 0.0105  # ~ the FMU's hover values (docs/model.md section 5)


def _alloc(mode: str, omega_max: float = 1400.0) -> Allocator:
    return Allocator(rotor_positions(0.315, -0.007), CT, CTQ, 0.0, omega_max, mode=mode)


@pytest.mark.slow
def test_inside_the_limits_both_modes_invert_the_allocation_matrix_exactly():
    f = torch.tensor([42.6, 30.0], dtype=torch.float64)
    M = torch.tensor([[0.3, -0.2, 0.05], [0.0, 0.1, -0.08]], dtype=torch.float64)
    for mode in ("desaturate", "clip"):
        a = _alloc(mode)
        omega, sat, lost, authority = a(f, M)
        achieved = (CT * omega**2) @ a.B.T  # [f, M] = B T'
        torch.testing.assert_close(achieved, torch.cat([f[:, None], M], -1), rtol=1e-12, atol=1e-12)
        assert not sat.any() and torch.all(lost.abs() < 1e-12)  # round-off of the achieved yaw (clip)


def test_a_large_yaw_demand_costs_yaw_only():
    # hover thrust near the limit (90 %) and a yaw moment no rotor set can give: the desaturating
    # allocation keeps f, M_1, M_2 exactly and gives up only the yaw it cannot have; the clip
    # loses thrust and roll/pitch as well
    w_max = 881.0 / 0.9**0.5
    f = torch.tensor([4 * CT * 881.0**2], dtype=torch.float64)
    M = torch.tensor([[0.2, -0.1, 3.0]], dtype=torch.float64)
    d, c = _alloc("desaturate", w_max), _alloc("clip", w_max)
    (wd, sd, lost_d, _), (wc, sc, _, _) = d(f, M), c(f, M)
    got_d, got_c = (CT * wd**2) @ d.B.T, (CT * wc**2) @ c.B.T
    torch.testing.assert_close(got_d[0, :3], torch.cat([f, M[0, :2]]), rtol=1e-12, atol=1e-12)
    assert wd.max() <= w_max * (1 + 1e-12) and wd.min() >= 0
    assert 0 < float(lost_d[0]) < 3.0 and float(got_d[0, 3]) == pytest.approx(3.0 - float(lost_d[0]), abs=1e-9)
    assert bool(sd[0]) and bool(sc[0])
    assert abs(float(got_c[0, 0] - f[0])) > 1.0  # the clip changed the thrust by more than 1 N


def _yaw_step(t0: float = 1.0, yaw: float = 0.5):
    before, after = hover((0.0, 0.0, -2.0), 0.0), hover((0.0, 0.0, -2.0), yaw)
    return lambda t: before(t) if t < t0 else after(t)


@pytest.mark.slow
@pytest.mark.parametrize("mode", ["desaturate", "clip"])
def test_a_yaw_step_near_the_thrust_limit(mode):
    # hover needs 881 rad/s per rotor (90 % of the thrust at omega_max); a 0.5 rad yaw step at
    # t = 1 s asks for ~4 N m of yaw, ~100 N per rotor pair difference
    veh = Vehicle(omega_max=881.0 / 0.9**0.5)
    run = make_run("geometric", vehicle=veh, trajectory=_yaw_step(), wind=make_wind(None),
                   sim=SimParams(duration=6.0, transient=0.5, start_on_trajectory=False))  # fmt: skip
    run = run.__class__(**{**run.__dict__, "controller": type(run.controller)(name="geometric", allocation=mode)})
    res = fly(run)
    ts, s = res.timeseries, res.summary.iloc[0]
    dz = np.abs(ts.x_3 + 2.0).max()
    if mode == "desaturate":
        assert s.status == "ok" and (ts.R_33 > 0.9).all()  # never close to flipping
        assert dz < 0.05, dz  # altitude within a few centimetres
        assert ts.yaw_given_up.max() > 0.5  # it did give up yaw: the check has teeth
        assert ts.saturated.any()
    else:  # the per-rotor clip: the same step costs altitude (kept for comparison)
        assert dz > 0.1, dz
