"""Timed events (quadnn/events.py): tunable plant parameters set between periods, validated
before flight, logged per row, and the flights they make against closed forms."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from omegaconf import OmegaConf
from scipy.integrate import solve_ivp

from flights import make_run
from quadnn.config import build, schema
from quadnn.events import Event
from quadnn.params import ConfigError, SimParams
from quadnn.plant import BatchPlant
from quadnn.simulation import Flight
from quadnn.trajectory import hover
from quadnn.wind import make_wind

RATE = 500.0


def _fly(run, native: bool = False):
    with BatchPlant(1, fmu_path=run.plant.path(), params=run.plant.params) as plant:
        return Flight(run, plant, [run.sim.seed], np.zeros((1, 3)), native=native).fly()


def _hover_run(controller: str, events: list, duration: float, **kw):
    sim = SimParams(duration=duration, transient=0.0, rate=RATE, **kw)
    return make_run(controller, trajectory=hover(), wind=make_wind(None), sim=sim, aero=False, events=events)


def test_an_event_acts_from_the_period_starting_at_its_time_and_not_before():
    # rows hold the state at t_k: with the rotor lost at t = 0.1 s (period 50) the rows up to t_50 are the
    # unperturbed flight's bit for bit and the row at t_51 differs; at 0.1003 s it moves to period 51
    base = _fly(_hover_run("geometric", [], 0.2)).timeseries
    for t_event, k in ((0.1, 50), (0.1003, 51)):
        got = _fly(_hover_run("geometric", [Event(t=t_event, set={"eta_1": 0.5})], 0.2))
        ts = got.timeseries
        num = base.select_dtypes("number").columns
        delta = [c for c in num if c.startswith("Delta")]  # the true disturbance at t_k: already the new eta
        state = [c for c in num if c not in delta]
        assert np.array_equal(ts[state].iloc[: k + 1].to_numpy(), base[state].iloc[: k + 1].to_numpy())
        assert np.array_equal(ts[delta].iloc[:k].to_numpy(), base[delta].iloc[:k].to_numpy())
        assert not np.array_equal(ts["v_3"].iloc[k + 1], base["v_3"].iloc[k + 1])
        assert ts["plant_eta_1"].iloc[k - 1] == 1.0 and (ts["plant_eta_1"].iloc[k:] == 0.5).all()
        applied = json.loads(got.summary["events_applied"].iloc[0])
        assert applied == [{"t": pytest.approx(k / RATE, abs=1e-15), "set": {"eta_1": 0.5}}]


@pytest.mark.slow
def test_a_payload_gives_the_geometric_controller_the_closed_form_dip():
    # the controller keeps m0 = 4.34 kg while the plant takes m1 = 5.2 kg at t = 1 s. Level hover, aero
    # off: m1 e'' + k_v e' + k_x e = (m1 - m0) g with k_x = 16 m0, k_v = 5.6 m0 (eq. A, Lee 2010's
    # gains per kg), e(1) = e'(1) = 0: the sink settles at (m1 - m0) g / k_x = 0.1215 m, no recovery
    # (the geometric controller has no integral action). The loop samples at 500 Hz and holds:
    # the difference from the continuous closed form is O(dt), ~0.3 % of the dip.
    m0, m1, g, t_ev, T = 4.34, 5.2, 9.81, 1.0, 5.0
    ts = _fly(_hover_run("geometric", [Event(t=t_ev, set={"m": m1})], T)).timeseries
    kx, kv = 16.0 * m0, 5.6 * m0
    t = ts["t"].to_numpy()
    after = t >= t_ev
    sol = solve_ivp(lambda _, y: [y[1], ((m1 - m0) * g - kv * y[1] - kx * y[0]) / m1], (t_ev, T), [0.0, 0.0],
                    t_eval=t[after], rtol=1e-12, atol=1e-14)  # fmt: skip
    ez = ts["ex_3"].to_numpy()
    e_ss = (m1 - m0) * g / kx
    assert np.abs(ez[~after]).max() < 1e-9  # hovering before the payload
    assert np.abs(ez[after] - sol.y[0]).max() < 0.005 * e_ss
    assert ez[-1] == pytest.approx(e_ss, rel=2e-3)
    zeta = kv / (2 * math.sqrt(kx * m1))  # 0.64: one overshoot of exp(-pi zeta / sqrt(1 - zeta^2)) = 7.3 %
    assert ez.max() == pytest.approx(e_ss * (1 + math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))), rel=5e-3)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("events=[{t: 3, set: {eta_3: 0.7}}]", r"events\[0\].t = 3.0: must be inside the flight"),
        ("events=[{t: 1, set: {eta_5: 0.7}}]", r"events\[0\].set.eta_5: not a tunable plant parameter"),
        ("events=[{t: 1, set: {r_p: 0.2}}]", r"events\[0\].set.r_p: not a tunable"),
        ("events=[{t: 1, set: {eta_3: 1.7}}]", r"events\[0\].set.eta_3 = 1.7: must be in \[0, 1\]"),
        ("events=[{t: 1, set: {tau_up: -0.1}}]", r"events\[0\].set.tau_up = -0.1: must be in \[0, 10\]"),
        ("events=[{t: 1, set: {m: .nan}}]", r"events\[0\].set.m = nan: must be a finite number"),
        ("events=[{t: 1, set: {}}]", r"events\[0\].set = \{\}: must map tunable parameters"),
        ("events=[{t: 1, set: {omega_min: 2000}}]", "leaves omega_min = 2000 above omega_max = 1400"),
    ],
)
def test_bad_events_fail_before_flight_naming_the_key(override, message):
    cfg = OmegaConf.merge(schema(), OmegaConf.from_dotlist([override, "sim.duration=2", "sim.transient=0"]))
    with pytest.raises(ConfigError, match=message):
        build(cfg)


def test_bad_motor_constants_fail_before_flight_naming_the_key():
    for override, message in (("vehicle.tau_up=-0.01", "vehicle.tau_up = -0.01"),
                              ("vehicle.eta=[1,1,1.2,1]", r"vehicle.eta = \[1.0, 1.0, 1.2, 1.0\]: must be 4 values"),
                              ("vehicle.omega_dot_max=.inf", "vehicle.omega_dot_max = inf")):  # fmt: skip
        with pytest.raises(ConfigError, match=message):
            build(OmegaConf.merge(schema(), OmegaConf.from_dotlist([override])))
