"""The closed loop as the controller describes it: ``Omega_c`` is the rate of ``R_c``, and both
networks' estimates converge to the plant's true disturbances (issue 11).

The true disturbances are the FMU's outputs ``Delta1 = U'_e - U_e``, ``Delta2 = M'_e - M_e``
(docs/model.md section 6). Every flight here is against the FMU plant, on the compiled backend but
one (the model acceleration's, a structure no other test builds: eager, see there).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from flights import make_run
from quadnn.config import GustConf, WindConf
from quadnn.consistency import columns, domega_c_error, omega_c_error, rate_of_Rc, relative_rms
from quadnn.params import SimParams
from quadnn.simulation import fly
from quadnn.trajectory import figure8, hover

AX = ("1", "2", "3")


def _hover(duration: float, acceleration: str = "measured", backend: str = "compiled") -> pd.DataFrame:
    """Hover at 2 m in a constant 8 m/s wind (the issue's case), from rest."""
    sim = SimParams(duration=duration, transient=5.0, backend=backend)
    wind = WindConf(speed=8.0).model()
    return fly(make_run(trajectory=hover((0, 0, -2)), wind=wind, sim=sim, acceleration=acceleration)).timeseries


@pytest.fixture(scope="module")
def hover_40s() -> pd.DataFrame:
    return _hover(40.0)


@pytest.fixture(scope="module")
def paper_flight() -> pd.DataFrame:
    """The paper scenario: figure-eight, 8 m/s, light turbulence, 3 m/s gust at 12 s."""
    wind = WindConf(speed=8.0, turbulence="light", gust=GustConf()).model()
    sim = SimParams(duration=25.0, transient=5.0, backend="compiled")
    eight = figure8(center=(0, 0, -2), size=2.0, period=10.0)
    return fly(make_run("adaptive", trajectory=eight, wind=wind, sim=sim)).timeseries


@pytest.mark.slow
def test_omega_c_is_the_rate_of_R_c_at_hover_in_wind(hover_40s):
    # measured acceleration in dA, ddA (quadnn/controllers/acceleration.py): relative RMS 0.0013
    # (issue 11's bound 5 %); the rate is not trivial (RMS 0.04 rad/s, 0.9 rad/s at t = 0.1 s)
    assert omega_c_error(hover_40s) < 0.05
    _, fd = rate_of_Rc(hover_40s)
    assert np.sqrt((fd**2).sum(1).mean()) > 0.01


@pytest.mark.slow
def test_omega_c_from_the_model_acceleration_is_not_the_rate_of_R_c():
    # the paper's dv (eq. E1 with Delta1_bar) is off by (Delta1_bar - Delta1)/m in wind: the
    # analytic Omega_c misses the rate of R_c by a relative RMS of 1.19 over 10 s (both backends, 1.18998 on
    # 2026-12-24). Eager: its compiled period would be an artifact of its own (~1 min to build against a
    # ~30 s eager flight), and the backends' agreement is tests/test_compiled.py's business
    assert omega_c_error(_hover(10.0, acceleration="model", backend="eager")) > 0.5


@pytest.mark.slow
def test_omega_c_is_the_rate_of_R_c_on_the_paper_scenario(paper_flight):
    # turbulence changes the disturbance within a period; the measured one lags by dt/2
    # (measured: 0.023)
    assert omega_c_error(paper_flight) < 0.05


@pytest.mark.slow
def test_domega_c_is_the_rate_of_omega_c(hover_40s):
    # ddA with the measured disturbance's rate and d^2 Delta1_bar/dt^2 by difference quotients,
    # both low-passed (20 ms; quadnn/controllers/acceleration.py): relative RMS measured 0.025 at
    # hover, 0.018 on a figure-eight in constant 8 m/s wind (0.0003 without the filters, which the
    # loop under saturation needs; see RATE_FILTER, estimate_second_rate). (Dryden turbulence is
    # driven by white noise, so the disturbance's rate is rough at the period scale and no one-step
    # feedforward predicts it: 0.93 on the paper scenario, where Omega_c itself still agrees within
    # 2.3 %; docs/results.md.)
    assert domega_c_error(hover_40s) < 0.06
    sim = SimParams(duration=10.0, transient=5.0, backend="compiled")
    eight = figure8(center=(0, 0, -2), size=2.0, period=10.0)
    ts = fly(make_run(trajectory=eight, wind=WindConf(speed=8.0).model(), sim=sim)).timeseries
    assert domega_c_error(ts) < 0.06
    assert omega_c_error(ts) < 0.01


@pytest.mark.slow
def test_both_estimates_converge_to_the_true_disturbances_at_hover(hover_40s):
    # last 10 s of 40 s: Delta1_bar within 5 % where |Delta1| > 0.5 N (measured 1.9 %, 2.0 %);
    # Delta2_bar with Delta2's sign and within 25 % where |Delta2| > 0.005 N m (measured -2.5 %)
    last = hover_40s[hover_40s.t >= 30.0]
    true1, est1 = columns(last, "Delta1").mean(0), columns(last, "Delta1_bar").mean(0)
    big1 = np.abs(true1) > 0.5
    assert big1.sum() == 2  # drag along the wind (e1) and the thrust change (e3): the test has content
    np.testing.assert_allclose(est1[big1], true1[big1], rtol=0.05)
    true2, est2 = columns(last, "Delta2").mean(0), columns(last, "Delta2_bar").mean(0)
    big2 = np.abs(true2) > 0.005
    assert big2.sum() == 1  # the pitch moment of the rotors' flapping in the wind (+0.020 N m)
    assert np.all(np.sign(est2[big2]) == np.sign(true2[big2]))
    np.testing.assert_allclose(est2[big2], true2[big2], rtol=0.25)


@pytest.mark.slow
def test_both_estimates_track_the_disturbances_on_the_paper_scenario(paper_flight):
    # RMS(Delta_bar - Delta) below RMS(Delta) after the 5 s transient, for both networks
    # (measured: 0.49 position, 0.60 attitude)
    ts = paper_flight[paper_flight.t >= 5.0]
    assert relative_rms(columns(ts, "Delta1_bar"), columns(ts, "Delta1")) < 0.6
    assert relative_rms(columns(ts, "Delta2_bar"), columns(ts, "Delta2")) < 1.0
