"""The ``stiff_rotor`` vehicle preset: its hub constants from the centre-spring rotor model
(:mod:`quadnn.flapping`), and the attitude disturbance they give in the FMU (issue 11)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from flights import make_run
from quadnn.config import WindConf
from quadnn.flapping import hingeless, hover
from quadnn.params import SimParams, Vehicle
from quadnn.simulation import fly
from quadnn.ssp import vehicle_presets
from quadnn.trajectory import hover as hover_at

PAPER = Vehicle()


def stiff_rotor() -> Vehicle:
    p = vehicle_presets()["stiff_rotor"]
    return dataclasses.replace(PAPER, K_beta=p["K_beta"], C_alpha=p["C_alpha"])


def test_hover_state_is_the_blade_element_closed_form():
    # C_T = (sigma a/2)(theta_0/3 - lambda/2), lambda = sqrt(C_T/2), T = m g/4 = rho pi R^2 (Omega R)^2 C_T:
    # the fixed point by iteration (independent of the quadratic's root); Omega ~ 882 rad/s (docs/model.md section 5)
    sigma = 2 * 0.018 / (math.pi * 0.165)
    ct = 0.005
    for _ in range(200):
        ct = sigma * 5.5 / 2 * (0.153 / 3 - math.sqrt(ct / 2) / 2)
    h = hover(PAPER)
    assert h.C_T == pytest.approx(ct, rel=1e-12)
    assert h.omega == pytest.approx(math.sqrt(4.34 * 9.81 / 4 / (ct * 1.184 * math.pi * 0.165**2)) / 0.165, rel=1e-12)
    assert 870 < h.omega < 890


@pytest.mark.slow
def test_the_preset_holds_the_centre_spring_constants_for_S_beta_2():
    K, C = hingeless(PAPER, 2.0)
    v = stiff_rotor()
    assert v.K_beta == pytest.approx(K, rel=1e-3)  # yaml keeps 4 digits
    assert v.C_alpha == pytest.approx(C, rel=1e-3)
    # the articulated limit is the paper vehicle's flapping constant (0.00212 against the 0.002 it was given as)
    assert hingeless(PAPER, 0.0) == (0.0, pytest.approx(PAPER.C_alpha, rel=0.07))
    # the pitch moment S/(1 + S^2) peaks at S_beta = 1 (half the rigid rotor's in-phase moment)
    moment = [(lambda k, c: k * c)(*hingeless(PAPER, s)) for s in (0.5, 1.0, 2.0)]
    assert moment[1] > moment[0] and moment[1] > moment[2]


@pytest.mark.slow
@pytest.mark.parametrize("preset, low, high", [("paper", 0.01, 0.03), ("stiff_rotor", 0.1, 0.3)])
def test_attitude_disturbance_at_hover_in_8_m_s(preset, low, high):
    # hover in a constant 8 m/s wind, plain geometric controller, last 5 s of 15 s: the true pitch
    # disturbance Delta_2 is the four hub moments, 4 (N_b/2) K_beta alpha, plus the tilted thrusts
    # acting |d_v| above the centre of mass, m g |d_v| alpha, with alpha = C_alpha |u_h|, |u_h| ~ 8 m/s
    # (the tilt into the wind shortens it by 1 %): closed form within 10 %. Measured 0.0203 against
    # 0.0208 (paper), 0.229 against 0.230 (stiff_rotor): ~10x.
    v = PAPER if preset == "paper" else stiff_rotor()
    sim = SimParams(duration=15.0, transient=5.0, backend="compiled")
    ts = fly(make_run("geometric", trajectory=hover_at((0, 0, -2)), wind=WindConf(speed=8.0).model(), sim=sim,
                      vehicle=v)).timeseries  # fmt: skip
    last = ts[ts.t >= 10.0]
    D2 = last[["Delta2_1", "Delta2_2", "Delta2_3"]].mean().to_numpy()
    assert low < D2[1] < high, D2
    closed = (4 * (v.N_b / 2) * v.K_beta + v.m * v.g * abs(v.d_v)) * v.C_alpha * 8.0
    np.testing.assert_allclose(D2[1], closed, rtol=0.10)
