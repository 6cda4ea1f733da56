"""The baselines ``geometric_integral`` and ``l1``: what each must do in steady wind, and their config.

Hover at (0, 0, -2) in a constant 8 m/s wind for 20 s; means over the last 5 s. On the compiled
backend (its one-vehicle artifacts are built for tests/test_compiled.py anyway; the C loop flies
20 s in well under a second against ~40 s eager; the matched L1's artifact, built here, costs
what its eager flight did, 47-49 s, once per machine): what is asserted is the law's steady state,
and the backends' agreement is tests/test_compiled.py's and tests/test_native_loop.py's business.
The plant's true disturbance ``Delta_1`` (FMU output, docs/model.md section 6) is about
(-6.55, 0, 3.21) N there. Expected values are closed forms or the plain geometric controller's
own numbers from the same run; tolerances say what they cover.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from flights import make_run
from quadnn.config import WindConf
from quadnn.controllers.integral import clamped_step
from quadnn.controllers.l1 import L1Options, _gain
from quadnn.params import ConfigError, ControllerParams, SimParams
from quadnn.simulation import fly
from quadnn.trajectory import hover

AX = ("1", "2", "3")
M = 4.34  # kg, the default vehicle


def _hover(name: str, **options: object) -> dict[str, np.ndarray]:
    sim = SimParams(duration=20.0, transient=5.0, backend="compiled")
    run = make_run(name, trajectory=hover((0, 0, -2)), wind=WindConf(speed=8.0).model(), sim=sim, options=options)
    ts = fly(run).timeseries
    last = ts[ts.t >= 15.0]
    return {c: last[[f"{c}_{i}" for i in AX]].mean().to_numpy() for c in ("ex", "Delta1", "Delta1_bar", "Delta2",
                                                                           "Delta2_bar")}  # fmt: skip


@pytest.fixture(scope="module")
def geometric() -> dict[str, np.ndarray]:
    return _hover("geometric")


def test_clamped_integrator_holds_its_bound_and_stops_integrating_outward():
    import torch

    e, lim, dt = torch.tensor([0.9, -1.0, 0.5]), torch.tensor(1.0), torch.tensor(0.1)
    nxt, used = clamped_step(e, torch.tensor([2.0, -3.0, -1.0]), dt, lim)
    torch.testing.assert_close(nxt, torch.tensor([1.0, -1.0, 0.4]))  # clipped; held; free
    torch.testing.assert_close(used, torch.tensor([2.0, 0.0, -1.0]))  # the held one integrates nothing
    nxt, used = clamped_step(torch.tensor([-1.0]), torch.tensor([5.0]), dt, lim)  # on the clamp, inward: free
    torch.testing.assert_close(nxt, torch.tensor([-0.5]))


def test_l1_adaptation_gain_is_phi_inverse_times_the_transition():
    # Phi(Ts) = int_0^Ts e^{-a t} dt by the trapezoid rule on 20001 points (independent of the
    # closed form); the law's gain is e^{-a Ts} / Phi(Ts); 1 / Ts in the fast-sampling limit
    a, Ts = 5.0, 0.01
    t = np.linspace(0.0, Ts, 20001)
    phi = np.trapezoid(np.exp(-a * t), t)
    assert _gain(a, Ts) == pytest.approx(math.exp(-a * Ts) / phi, rel=1e-9)
    assert _gain(a, 1e-6) * 1e-6 == pytest.approx(1.0, rel=1e-5)


@pytest.mark.slow
def test_integral_terms_remove_the_offset_and_equal_the_disturbance(geometric):
    pid = _hover("geometric_integral")
    # the plain controller leaves the position offset downwind that balances the disturbance,
    # e_x = -Delta_1 / k_x (eqs. A, E1 at rest; k_x = 16 m = 69.4 N/m): measured 0.0957 m against 0.0945
    m = 4.34
    np.testing.assert_allclose(geometric["ex"][[0, 2]], -geometric["Delta1"][[0, 2]] / (16.0 * m), rtol=0.03)
    assert np.abs(pid["ex"]).max() < 1e-3  # the integrator removes it (measured 9e-5 m)
    big = np.abs(pid["Delta1"]) > 0.5
    assert big.sum() == 2
    # at rest the position integral term balances the true disturbance (measured 0.1 %)
    np.testing.assert_allclose(pid["Delta1_bar"][big], pid["Delta1"][big], rtol=0.01)


@pytest.mark.slow
def test_anti_windup_caps_the_integral_term():
    # the cap 0.5 N/kg x 4.34 kg = 2.17 N is below |Delta_1| on e1 and e3: the term sits on it
    pid = _hover("geometric_integral", max_force_per_kg=0.5)
    np.testing.assert_allclose(np.abs(pid["Delta1_bar"][[0, 2]]), 0.5 * M, rtol=1e-9)
    assert np.abs(pid["ex"][[0, 2]]).min() > 0.01  # so an offset remains


@pytest.mark.slow
def test_l1_estimates_converge_to_the_true_disturbances(geometric):
    l1 = _hover("l1")
    big1, big2 = np.abs(l1["Delta1"]) > 0.5, np.abs(l1["Delta2"]) > 0.005
    assert big1.sum() == 2 and big2.sum() == 1  # drag and thrust change; the pitch moment
    # the low-pass filter's output equals sigma at steady state, and sigma the predictor's
    # residual (measured 1.0 % and 0.5 %: the Euler predictor's O(a_v dt) bias)
    np.testing.assert_allclose(l1["Delta1_bar"][big1], l1["Delta1"][big1], rtol=0.02)
    np.testing.assert_allclose(l1["Delta2_bar"][big2], l1["Delta2"][big2], rtol=0.02)
    assert np.abs(l1["ex"]).max() < 0.02 * abs(geometric["ex"][0])  # measured 2.7 mm vs 0.28 m


@pytest.mark.slow
def test_l1_matched_compensates_only_the_thrust_axis(geometric):
    # L1Quad's choice: the lateral force is estimated but not compensated, so the downwind offset
    # stays the plain controller's (within 5 %: the thrust-axis compensation moves the tilt slightly)
    l1m = _hover("l1", compensate="matched")
    assert l1m["ex"][0] == pytest.approx(geometric["ex"][0], rel=0.05)
    assert abs(l1m["Delta1_bar"][0]) < 0.1 * abs(l1m["Delta1"][0])


@pytest.mark.parametrize(
    "name,options,words",
    [
        ("l1", {"Ts": 0.003}, r"controller\.options\.Ts = 0\.003: must be 0 \(one control period\) or a whole"),
        ("l1", {"Ts": 0.001}, r"controller\.options\.Ts = 0\.001: must be 0"),
        ("l1", {"compensate": "some"}, r"controller\.options\.compensate = 'some': allowed \['full', 'matched'\]"),
        ("l1", {"bandwidth": 3}, r"controller\.options\.bandwidth: not a key of controller 'l1'; allowed \["),
        ("geometric_integral", {"ki_x_per_kg": -1}, r"controller\.options\.ki_x_per_kg = -1: must be .*>= 0"),
        ("geometric_integral", {"c1": float("nan")}, r"controller\.options\.c1 = nan: must be a finite number"),
        ("geometric", {"ki_R": 1.0}, r"controller\.options\.ki_R: not a key of controller 'geometric'; allowed \[\]"),
    ],
)
def test_controller_options_are_checked_against_the_controller(name, options, words):
    with pytest.raises(ConfigError, match=words):
        ControllerParams(name=name, options=options).resolve(SimParams())


def test_ts_that_is_a_multiple_of_the_period_is_accepted():
    opts = ControllerParams(name="l1", options={"Ts": 0.01}).resolve(SimParams()).options
    assert opts == L1Options(Ts=0.01)
