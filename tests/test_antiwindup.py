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
    thrust = torch.tensor([10.0, 20.0, 30.0], dtype=torch.float64)
    out = ctrl.on_allocation(old, new, torch.tensor([0.0, 0.5, 1.0], dtype=torch.float64), thrust)
    for w_out, w_old in zip(out.position, old.position, strict=True):
        want = torch.tensor([0.0, 0.5, 1.0], dtype=torch.float64).reshape(3, 1, 1).expand_as(w_old)
        torch.testing.assert_close(w_out - w_old, want)
    off = make_controller(Vehicle(), ControllerParams(name="adaptive", options={"anti_windup": False}))
    out = off.on_allocation(old, new, torch.zeros(3, dtype=torch.float64), thrust)
    assert out.position is new.position and out.attitude is new.attitude  # the laws' step, unscaled
    assert torch.equal(out.accel.f[:, 0], thrust)  # the allocated thrust, for the next measurement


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
    # limits they fly too, so the counterfactual is no longer a test; docs/results.md, robustness grid.)
    traj = helix(center=(0, 0, -1), radius=2.0, period=7.0, climb_rate=0.3)
    wind = WindConf(speed=10.0, turbulence="moderate").model()
    sim = SimParams(duration=25.0, transient=5.0, log_every=0, backend="compiled")
    seeds = [0, 1, 2]
    geo = fly(make_run("geometric", trajectory=traj, wind=wind, sim=sim), batch=3, seeds=seeds).summary
    ada = fly(make_run("adaptive", trajectory=traj, wind=wind, sim=sim), batch=3, seeds=seeds).summary
    assert (geo.status == "ok").all() and (ada.status == "ok").all()
    assert (ada.rmse_ex.to_numpy() <= geo.rmse_ex.to_numpy()).all(), (ada.rmse_ex, geo.rmse_ex)


@pytest.mark.parametrize("name", ["geometric", "adaptive", "geometric_integral", "l1"])
def test_the_measured_acceleration_takes_the_thrust_the_rotors_were_given(name):
    # one eager period per vehicle: level at hover height, 0 m (vehicle 0) or 3 m (vehicle 1)
    # below the reference, so vehicle 1's thrust command exceeds 4 C'_T omega_max^2 and saturates.
    # The state the next period measures against holds C'_T sum omega_j^2 of the allocated speeds,
    # the commanded f only where nothing saturated (quadnn/controllers/acceleration.py).
    from quadnn.allocation import Allocator, rotor_positions
    from quadnn.controllers import make_controller
    from quadnn.period import ControlStep

    veh, CT = Vehicle(), 1.37e-5
    alloc = Allocator(rotor_positions(veh.d_h, veh.d_v), CT, 0.0105, veh.omega_min, veh.omega_max)
    step = ControlStep(make_controller(veh, ControllerParams(name=name)), alloc, 0.002, [0, 1])
    y = torch.zeros(2, 18, dtype=torch.float64)
    y[:, 6:15] = torch.eye(3, dtype=torch.float64).flatten()
    y[:, 2] = torch.tensor([-2.0, 1.0])  # NED: 3 m below the reference for vehicle 1
    xd = torch.zeros(5, 3, dtype=torch.float64)
    xd[0, 2] = -2.0
    with torch.inference_mode():
        omega, block = step(y, xd, torch.eye(3, dtype=torch.float64))
    state = step.state
    f_meas = (state if name == "geometric" else state.accel).f[:, 0]
    delivered = CT * (omega * omega).sum(-1)
    torch.testing.assert_close(f_meas, delivered, rtol=1e-14, atol=0.0)
    f_cmd = block[:, step.columns.index("f")]
    assert f_cmd[1] > delivered[1] * 1.2, (f_cmd, delivered)  # saturated: the rotors fall short
    torch.testing.assert_close(delivered[0], f_cmd[0], rtol=1e-12, atol=0.0)  # hover: as commanded


def _robustness_module():
    """experiments/robustness.py, imported by path (experiments/ is scripts, not a package)."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "experiments" / "robustness.py"
    spec = importlib.util.spec_from_file_location("robustness", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.slow
@pytest.mark.parametrize(
    ("turbulence", "speed", "seeds"), [("severe", 0.0, 3), ("severe", 4.0, 3), ("severe", 8.0, 3), ("light", 0.0, 5)]
)
def test_the_light_vehicle_flies_the_fast_circle_where_the_geometric_does(turbulence, speed, seeds):
    # robustness-grid cells (0.7x mass, fast circle 0.38 g) that the adaptive controller lost while
    # the geometric flew. Severe, 3 seeds: with d^2 Delta1_bar/dt^2 by the raw difference quotient,
    # seed 0 of each flipped (0 m/s: R_33 < 0 at t = 19.6 s; dOmega_c chattering at the control
    # period under saturation until the thrust command crossed zero); low-passed
    # (estimate_second_rate) they fly. Light at 0 m/s, 5 seeds: with the commanded thrust in the
    # measured acceleration, seeds 3 and 4 stayed saturated from the start and flipped (t = 3.0 s);
    # with the allocated thrust they fly (measured 0.034 / 0.037 m against 0.053 / 0.061 geometric).
    # Every seed flies and the cell's mean is at most the geometric's.
    threads = torch.get_num_threads()
    try:
        rows = _robustness_module().fly_cell(((0.7, speed, turbulence, "fast_circle"), seeds))
    finally:
        torch.set_num_threads(threads)  # fly_cell pins its worker process to one thread
    status = {(r["controller"], r["seed"]): r["status"] for r in rows}
    assert all(s == "ok" for s in status.values()), status
    mean = {c: np.mean([r["rmse_ex"] for r in rows if r["controller"] == c]) for c in ("geometric", "adaptive")}
    assert mean["adaptive"] <= mean["geometric"], mean


def _second_rates(dD1_series: torch.Tensor, dt: float) -> torch.Tensor:
    """``estimate_second_rate`` period after period on a series of ``Delta1_bar`` rates ``(n, 3)``."""
    from quadnn.controllers import acceleration as accel

    prev, out = accel.initial(1), []
    z = torch.zeros(1, 3, dtype=torch.float64)
    for k, dD1 in enumerate(dD1_series):
        valid = torch.full((1, 1), float(min(k, 2)), dtype=torch.float64)
        meas = accel.Measured(z, z, prev.dD1, prev.ddD1, torch.tensor(dt, dtype=torch.float64), valid > 1)
        out.append(accel.estimate_second_rate(meas, dD1[None]))
        prev = prev._replace(dD1=dD1[None], ddD1=out[-1])
    return torch.cat(out)


def test_the_estimates_second_rate_is_low_passed():
    from quadnn.controllers.acceleration import RATE_FILTER

    dt = 0.002
    a = 1 - np.exp(-dt / RATE_FILTER)  # the first-order filter's gain per period (0.095 at 2 ms, 20 ms)
    n = np.arange(400, dtype=np.float64)
    # a ramp of the rate, slope 3 N/s^2: the quotient is 3 from the second period on; the filter's
    # step response 3 (1 - (1 - a)^(k - 1)) (zero until there are two periods)
    ramp = _second_rates(torch.tensor(3.0 * n * dt)[:, None].expand(-1, 3).contiguous(), dt)[:, 0].numpy()
    want = np.where(n >= 2, 3.0 * (1 - (1 - a) ** (n - 1)), 0.0)
    np.testing.assert_allclose(ramp, want, rtol=1e-9, atol=1e-12)
    # a period-2 swing of the rate (+-q dt/2, quotient +-q: the chatter of issue 11 item 7) is cut
    # to a / (2 - a) q in steady state (0.05 q at 2 ms), where the raw quotient passes q whole
    q = 10.0
    swing = _second_rates(torch.tensor(q * dt / 2 * (-1.0) ** n)[:, None].expand(-1, 3).contiguous(), dt)
    amp = swing[-100:, 0].abs().max().item()
    assert amp == pytest.approx(a / (2 - a) * q, rel=1e-6)
