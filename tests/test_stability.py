"""quadnn.stability: the paper's Prop. 2 conditions, checked against closed forms, and wired into build()."""

from __future__ import annotations

import math

import pytest

from flights import make_run
from quadnn import stability
from quadnn.config import Config, build
from quadnn.params import ConfigError, ControllerParams, GeometricGains, NetworksParams
from quadnn.trajectory import hover


def _rows(run, a=None):
    return {r.name.split(" (")[0]: r for r in stability.conditions(run, a)}


def test_the_bounds_on_c1_and_c2_are_the_papers_closed_forms():
    rows = _rows(make_run("adaptive"))
    # eq. c10: sqrt(k_x/m) = sqrt(kx_per_kg) = 4; eq. c20 with J = (0.082, 0.0845, 0.1377), kR = 8.81,
    # psi1 = 0.1: min(sqrt(8.81 * 0.082) / 0.1377, sqrt(2 * 8.81 / (0.1377 * 1.9))) = min(6.172, 8.207)
    assert rows["c1"].bound == "< sqrt(k_x/m) = 4" and rows["c1"].ok
    assert rows["c2"].bound == f"< {min(math.sqrt(8.81 * 0.082) / 0.1377, math.sqrt(2 * 8.81 / (0.1377 * 1.9))):.4g}"
    assert rows["beta"].value == pytest.approx(math.sqrt(0.1 * 1.9))


def test_the_default_networks_are_not_certified_and_small_bounds_are():
    # with V_max = 30, W_max = 12.8 the term C2_1 Z_M1 = 0.25 (V_M + W_M) sqrt(V_M^2 + W_M^2) = 349
    # dwarfs k_x (1 - beta)
    run = make_run("adaptive")
    rows = _rows(run)
    assert rows["C3_1 = C2_1 Z_M1"].value == pytest.approx(0.25 * 42.8 * math.sqrt(30**2 + 12.8**2))
    assert not stability.certified(stability.conditions(run))
    # the conditions can hold: found by a random search over gains (hover at 2 m, tight network
    # bounds, a strong leak), with position gains ~40x and kR ~60x Lee's, and then the guaranteed
    # ultimate bound is ~55 (in the units of the joint error norm; it holds 1/gamma terms, so it moved
    # from ~360 when the attitude gamma_w went from 0.01 to 1): sufficient, far from sharp
    nets = NetworksParams(
        position={"W_max": 0.2, "V_max": 0.2, "kappa": 20.0, "c": 0.75},
        attitude={"W_max": 0.05, "V_max": 0.05, "kappa": 20.0, "c": 2.85},
    )
    gains = GeometricGains(kx_per_kg=700.0, kv_per_kg=220.0, kR=540.0, kOmega=0.4)
    run_ok = make_run("adaptive", network=nets, gains=gains, trajectory=hover((0, 0, -2)))
    rows = stability.conditions(run_ok, stability.Assumptions(psi1=0.01, ex_max=0.05))
    assert stability.certified(rows), stability.table(rows)
    assert rows[-1].name.startswith("ultimate bound") and 20 < rows[-1].value < 200


def test_a_config_violating_eq_c10_is_refused_before_it_flies_unless_overridden():
    nets = NetworksParams(position={"c": 5.0})
    with pytest.raises(ConfigError, match=r"network\.position\.c = 5: violates eq\. c10 .*stability\.override=true"):
        build(Config(network=nets))
    ok = build(Config(network=nets, stability=stability.Assumptions(override=True)))
    assert ok.networks.position.c == 5.0
    # controllers Prop. 2 does not cover are not checked
    build(Config(network=nets, controller=ControllerParams(name="geometric")))


def test_the_summary_line_names_what_fails():
    line = stability.summary(make_run("adaptive"))
    assert "not certified" in line and "lambda_min(N1)" in line
    assert "not covered" in stability.summary(make_run("l1"))
    assert "not covered" in stability.summary(
        make_run("adaptive", network=NetworksParams(position={"architecture": "deep"}))
    )
