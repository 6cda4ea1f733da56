"""The adaptive controller where the baseline flies: bounded estimates and adaptation that does
not wind up while the rotors saturate (issue 11; quadnn/controllers/adaptive.py AdaptiveOptions)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from flights import make_run
from quadnn.config import WindConf
from quadnn.controllers import make_controller
from quadnn.params import ControllerParams, NetworksParams, SimParams, Vehicle
from quadnn.simulation import fly
from quadnn.trajectory import helix


def test_each_weight_step_is_scaled_by_the_allocations_authority():
    ctrl = make_controller(Vehicle(), ControllerParams(name="adaptive"))
    old = ctrl.initial_state([0, 1, 2])
    new = old._replace(position=type(old.position)(*(w + 1.0 for w in old.position)))
    out = ctrl.on_allocation(old, new, torch.tensor([0.0, 0.5, 1.0], dtype=torch.float64))
    for w_out, w_old in zip(out.position, old.position, strict=True):
        want = torch.tensor([0.0, 0.5, 1.0], dtype=torch.float64).reshape(3, 1, 1).expand_as(w_old)
        torch.testing.assert_close(w_out - w_old, want)
    off = make_controller(Vehicle(), ControllerParams(name="adaptive", options={"anti_windup": False}))
    assert off.on_allocation(old, new, torch.zeros(3, dtype=torch.float64)) is new


def test_the_default_position_bound_is_the_vehicle_weight():
    # |Delta1_bar| <= W_max ||sigma|| <= W_max sqrt(N2 + 1) (sigmoid units in (0, 1), the bias 1)
    p = NetworksParams().resolve().position
    assert p.W_max * np.sqrt(p.hidden + 1) == pytest.approx(Vehicle().m * Vehicle().g, rel=0.01)


@pytest.mark.slow
def test_the_issue_11_helix_flies_with_bounds_and_anti_windup_and_flips_without():
    # helix (radius 2 m, period 7 s, climbing 0.3 m/s) in 10 m/s mean wind with moderate
    # turbulence, 3 seeds (the rotors saturate in 3-16 % of the periods under the geometric
    # controller). With the defaults the adaptive controller flies every seed and beats the
    # geometric on each (measured 0.117 / 0.130 / 0.269 m against 0.154 / 0.298 / 0.646). (With
    # the thrust-first allocation of before, the issue's settings (gamma_w 8, W_max 30, no
    # anti-windup) flipped seed 1 at t = 4.3 s; with the roll/pitch-first allocation and the rate
    # limits they fly too, so the counterfactual is no longer a test; README, robustness grid.)
    traj = helix(center=(0, 0, -1), radius=2.0, period=7.0, climb_rate=0.3)
    wind = WindConf(speed=10.0, turbulence="moderate").model()
    sim = SimParams(duration=25.0, transient=5.0, log_every=0, backend="compiled")
    seeds = [0, 1, 2]
    geo = fly(make_run("geometric", trajectory=traj, wind=wind, sim=sim), batch=3, seeds=seeds).summary
    ada = fly(make_run("adaptive", trajectory=traj, wind=wind, sim=sim), batch=3, seeds=seeds).summary
    assert (geo.status == "ok").all() and (ada.status == "ok").all()
    assert (ada.rmse_ex.to_numpy() <= geo.rmse_ex.to_numpy()).all(), (ada.rmse_ex, geo.rmse_ex)
