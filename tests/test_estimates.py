"""The position network's estimate converges to the plant's true disturbance Delta_1 (issue 11).

The true disturbance is the FMU's output ``Delta1 = U'_e - U_e`` (shared/DESIGN.md section 6).
The attitude network's estimate does not yet converge to Delta_2 (README, "Choices written
down"); only what holds is asserted here.
"""

from __future__ import annotations

import numpy as np
import pytest

from flights import make_run
from quadnn.config import GustConf, WindConf
from quadnn.params import SimParams
from quadnn.simulation import fly
from quadnn.trajectory import figure8, hover

AX = ("1", "2", "3")


@pytest.mark.slow
def test_delta1_bar_converges_to_delta1_in_steady_wind():
    # hover in a constant 8 m/s wind for 40 s: over the last 10 s the mean estimate is within 5 %
    # of the mean true disturbance on every axis where |Delta_1| > 0.5 N (measured: 0.2 % and 1.2 %)
    sim = SimParams(duration=40.0, transient=5.0, backend="compiled")
    ts = fly(make_run("adaptive", trajectory=hover((0, 0, -2)), wind=WindConf(speed=8.0).model(), sim=sim)).timeseries
    last = ts[ts.t >= 30.0]
    true = last[[f"Delta1_{i}" for i in AX]].mean().to_numpy()
    est = last[[f"Delta1_bar_{i}" for i in AX]].mean().to_numpy()
    big = np.abs(true) > 0.5
    assert big.sum() == 2  # drag along the wind (e1) and the thrust change (e3): the test has content
    np.testing.assert_allclose(est[big], true[big], rtol=0.05)


@pytest.mark.slow
def test_delta1_bar_tracks_delta1_on_the_paper_scenario():
    # figure-eight, 8 m/s, light turbulence, gust: the estimate's error is well below the
    # disturbance itself (RMS over the flight after the 5 s transient)
    wind = WindConf(speed=8.0, turbulence="light", gust=GustConf()).model()
    sim = SimParams(duration=25.0, transient=5.0, backend="compiled")
    ts = fly(make_run("adaptive", trajectory=figure8(center=(0, 0, -2), size=2.0, period=10.0), wind=wind, sim=sim))
    ts = ts.timeseries[ts.timeseries.t >= 5.0]
    true = ts[[f"Delta1_{i}" for i in AX]].to_numpy()
    err = ts[[f"Delta1_bar_{i}" for i in AX]].to_numpy() - true
    ratio = np.sqrt((err**2).sum(1).mean() / (true**2).sum(1).mean())
    assert ratio < 0.6, ratio
