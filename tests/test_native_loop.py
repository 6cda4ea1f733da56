"""The one-vehicle loop in C (quadnn/compiled/native_loop.py, csrc/loop1.c) flies exactly as the Python loop.

Every comparison is to the bit: the C loop runs the same artifact on the same inputs and does the
monitor's test, the log and the metrics with the same floating-point operations, so anything
short of equality is a defect (a reordered sum, a wind sample drawn for the wrong period).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

from flights import make_run
from quadnn.compiled.native_loop import WINDOW, NativeLoop, WindAhead
from quadnn.config import GustConf, WindConf
from quadnn.events import Event
from quadnn.params import SimParams, Vehicle
from quadnn.plant import BatchPlant
from quadnn.simulation import Flight
from quadnn.trajectory import Heading, circle, figure8, helix, hover, lissajous, reference_window, step
from quadnn.wind import SpatialField, make_wind, wind_window
from quadnn.wind.base import WindModel

PAPER_WIND = WindConf(speed=8.0, turbulence="light", gust=GustConf(start=0.3, duration=0.2))


def _fly(run, native: bool, progress=None, B: int = 1):
    """``B`` vehicles of ``run`` (seeds and starts of their own), by the native loop where it
    applies (``native``) or by Python."""
    offsets = 0.05 * np.random.default_rng(0).standard_normal((B, 3))
    seeds = [run.sim.seed + i for i in range(B)]
    with BatchPlant(B, fmu_path=run.plant.path(), params=run.plant.params) as plant:
        return Flight(run, plant, seeds, offsets, native=native).fly(on_progress=progress)


def _assert_same(a, b):
    if a.timeseries is None:
        assert b.timeseries is None
    else:
        pd.testing.assert_frame_equal(a.timeseries, b.timeseries, check_exact=True)
    cols = [c for c in a.summary.columns if c not in ("wall_time", "real_time_factor", "build_time")]
    pd.testing.assert_frame_equal(a.summary[cols], b.summary[cols], check_exact=True)


@pytest.mark.slow  # (the compiled artifacts: ~40 s each the first time)
@pytest.mark.parametrize(
    "controller, B, log_every",
    [
        ("adaptive", 1, 1), ("geometric", 1, 1), ("adaptive", 1, 0), ("adaptive", 1, 7),  # the static artifact
        ("adaptive", 3, 1),  # the dynamic batch-first one
        ("adaptive", 16, 1), ("adaptive", 600, 3),  # batch-last: one chunk, two chunks of 300
        ("adaptive", 1100, 2),  # three chunks, each flown through a window before the next
    ],
)  # fmt: skip
def test_the_native_loop_flies_bit_for_bit_as_the_python_loop(controller, B, log_every):
    # 0.9 s: over three wind windows (256 periods each) and the metrics' 256-row chunks, through the gust
    sim = SimParams(duration=0.9, transient=0.2, backend="compiled", log_every=log_every, seed=5)
    run = make_run(controller, trajectory=figure8(), wind=PAPER_WIND.model(), sim=sim)
    ref, nat = _fly(run, native=False, B=B), _fly(run, native=True, B=B)
    assert ref.timing.native_steps == 0 and nat.timing.native_steps == 450  # every period but the last row
    _assert_same(ref, nat)
    assert (nat.summary.status == "ok").all() and nat.timing.steps == ref.timing.steps == 450
    if B > 1:  # the vehicles flew flights of their own
        assert nat.summary.rmse_ex.nunique() == B


def test_a_log_segment_added_in_the_recorder_is_logged_by_both_loops(monkeypatch):
    # the log row is described once (Recorder.segments): a segment added there (the rotor speeds
    # again, from the plant outputs, and the block's first column again) reaches the C loop's log
    # with no edit to it, equal to the bit to the Python loop's and to the columns it copies
    from quadnn import layout
    from quadnn.recorder import Recorder

    base = Recorder.segments

    def more(logged):
        om = layout.OUT["omega_r"]
        return [*base(logged), ("again", ["om1", "om2", "om3", "om4"], "out", om.start), ("b0", ["b0"], "block", 0)]

    monkeypatch.setattr(Recorder, "segments", staticmethod(more))
    sim = SimParams(duration=0.3, transient=0.1, backend="compiled", log_every=1, seed=5)
    run = make_run("adaptive", trajectory=figure8(), wind=PAPER_WIND.model(), sim=sim)
    ref, nat = _fly(run, native=False), _fly(run, native=True)
    assert nat.timing.native_steps == 150
    _assert_same(ref, nat)
    ts = nat.timeseries
    np.testing.assert_array_equal(
        ts[["om1", "om2", "om3", "om4"]].to_numpy(), ts[[f"omega_r_{j}" for j in range(1, 5)]].to_numpy()
    )
    np.testing.assert_array_equal(ts["b0"].to_numpy(), ts["ex_1"].to_numpy())


def test_a_limit_added_to_the_monitor_stops_the_vehicle_in_both_loops_alike(monkeypatch):
    # the envelope is described once (DivergenceMonitor.limits): a limit added there (on the yaw
    # rate, at half its largest value in this flight) stops the vehicle in the C loop's fast test
    # too, which hands the period to the Python checks: same period, reason and rows as Python's
    from quadnn import layout
    from quadnn.monitor import DivergenceMonitor, Limit

    sim = SimParams(duration=0.3, transient=0.1, backend="compiled", log_every=1, seed=5)
    run = make_run("adaptive", trajectory=figure8(), wind=PAPER_WIND.model(), sim=sim)
    bound = 0.5 * _fly(run, native=False).timeseries["Omega_3"].abs().max()
    init = DivergenceMonitor.__init__

    def with_yaw_limit(self, *args, **kwargs):
        init(self, *args, **kwargs)
        self.limits.append(Limit("out", layout.OUTPUT_INDEX["Omega_3"], -bound, bound, "yaw rate"))

    monkeypatch.setattr(DivergenceMonitor, "__init__", with_yaw_limit)
    ref, nat = _fly(run, native=False), _fly(run, native=True)
    _assert_same(ref, nat)
    assert nat.summary.status.iloc[0] == "diverged" and nat.summary.reason.iloc[0].startswith("yaw rate at t=")
    assert 0 < nat.timing.native_steps < 150  # flown in C until the limit, then handed to Python


#: the paper wind plus fields over the airframe: shear, a gust front passing at 0.4 s, frozen turbulence
FIELDS = dataclasses.replace(PAPER_WIND, extra=[
    {"kind": "shear", "u_ref": 4.0, "h_origin": 2.0},
    {"kind": "gust_front", "amplitude": [-3.0, 0.0, -1.0], "speed": 8.0, "start": 0.4, "length": 1.0},
    {"kind": "frozen_turbulence", "sigma": 1.0, "length": 5.0, "modes": 16, "advection": [8.0, 0.0, 0.0]},
])  # fmt: skip


@pytest.mark.slow
@pytest.mark.parametrize("B", [1, 600])  # one vehicle; two chunks, each through a window before the next
def test_a_wind_field_flies_natively_bit_for_bit_as_the_python_loop(B):
    # the C loop asks the field for each chunk's rows by a callback (quadnn.compiled.native_loop._field_rows)
    sim = SimParams(duration=0.9, transient=0.2, backend="compiled", log_every=1, seed=5)
    run = make_run("adaptive", trajectory=figure8(), wind=FIELDS.model(), sim=sim)
    ref, nat = _fly(run, native=False, B=B), _fly(run, native=True, B=B)
    assert ref.timing.native_steps == 0 and nat.timing.native_steps == 450
    _assert_same(ref, nat)
    assert (nat.summary.status == "ok").all()
    uniform = _fly(dataclasses.replace(run, wind=PAPER_WIND.model()), native=True, B=min(B, 2))
    assert not np.array_equal(uniform.timeseries["vw_1"], ref.timeseries["vw_1"][: len(uniform.timeseries)])


@pytest.mark.slow
class _OffTheGrid(SpatialField):
    """A field that is undefined (NaN) from t = 0.2 s on the airframes of the vehicles whose centre
    is at x_2 > 0: vehicles that leave a tabulated field's grid in flight."""

    def velocity(self, t, points):
        off = (t >= 0.2) & (points[:, :1, 1:2] > 0)  # (n, 1, 1): per vehicle, by its centre
        return np.where(off, np.nan, 1.0) * np.ones(points.shape)


@pytest.mark.slow
def test_a_field_that_turns_non_finite_in_flight_stops_those_vehicles_as_the_python_loop_does():
    # the C loop's field callback is quadnn.wind.field.field_inputs, the Python step's: the period in
    # which a vehicle's airframe leaves the field is handed to Python, which stops it (failed); the rest fly on
    sim = SimParams(duration=0.4, transient=0.1, backend="compiled", log_every=1, seed=5)
    run = make_run("adaptive", trajectory=hover(), wind=_OffTheGrid(), sim=sim)
    ref, nat = _fly(run, native=False, B=4), _fly(run, native=True, B=4)
    _assert_same(ref, nat)
    failed = nat.summary.status == "failed"
    assert 0 < failed.sum() < 4, nat.summary[["status", "reason"]]
    assert nat.summary.reason[failed].str.startswith("non-finite wind at t=0.200 s").all()
    assert nat.timing.native_steps >= 100  # flown in C until then


def test_a_divergence_is_handed_to_the_python_checks_and_kept_as_they_keep_it():
    # the falling vehicle of test_closed_loop (omega_max too small for its weight): the native loop
    # flies until the monitor's fast test fails, the Python step marks it, with the same log
    weak = Vehicle(omega_max=500.0)
    sim = SimParams(duration=3.0, transient=0.2, max_position_error=2.0, start_on_trajectory=False,
                    backend="compiled")  # fmt: skip
    run = make_run("geometric", trajectory=figure8(), wind=make_wind(None), sim=sim)
    run = dataclasses.replace(run, vehicle=weak)  # a config cannot ask for it (quadnn.flapping.check_flyable)
    ref, nat = _fly(run, native=False), _fly(run, native=True)
    assert nat.timing.native_steps > 300  # natively until the period the fast test fails
    _assert_same(ref, nat)
    assert nat.summary.status[0] == "diverged" and "position error > 2.0 m" in nat.summary.reason[0]


class _Burst(WindModel):
    """A wind of ``speed`` m/s from ``t0`` on, for every vehicle or only for ``vehicle`` (no window
    of its own: one call per period)."""

    def __init__(self, t0: float, speed: float, vehicle: int | None = None) -> None:
        self.t0, self.speed, self.vehicle = t0, speed, vehicle

    def sampler(self, dt, rngs):
        def sample(t):
            vw = np.ones((len(rngs), 3))
            if t >= self.t0 - 1e-12:
                vw[slice(None) if self.vehicle is None else self.vehicle] = self.speed
            return vw

        return sample


@pytest.mark.slow
@pytest.mark.parametrize(
    "speed, status, reason",
    [
        (np.nan, "failed", "non-finite wind at t=0.300 s"),  # the monitor's input check, in Python
        (1e200, "diverged", "plant: vehicles [0] failed"),  # finite, but the FMU's state overflows: a plant error
    ],
)
def test_a_bad_wind_stops_the_run_as_the_python_loop_stops_it(speed, status, reason):
    sim = SimParams(duration=1.0, transient=0.1, backend="compiled")
    run = make_run("adaptive", trajectory=hover((0, 0, -1)), wind=_Burst(0.3, speed), sim=sim)
    ref, nat = _fly(run, native=False), _fly(run, native=True)
    assert nat.timing.native_steps >= 150
    _assert_same(ref, nat)
    s = nat.summary.iloc[0]
    assert s.status == status and reason in s.reason, s.reason
    assert s.t_end == pytest.approx(0.3 if status == "failed" else 0.302, abs=1e-9)


@pytest.mark.slow
@pytest.mark.slow
@pytest.mark.parametrize("speed", [np.nan, 1e200])
def test_one_bad_vehicle_in_a_window_flown_chunk_by_chunk_takes_it_back_to_its_start(speed):
    # 1,100 vehicles: three chunks, a window of 238 periods; vehicle 900 (the third chunk) meets
    # its bad wind in period 150, after the first two chunks flew the whole window: the window is
    # restored (controller state, FMU states, outputs, log rows) and flown period by period
    sim = SimParams(duration=0.6, transient=0.1, backend="compiled", log_every=3)
    run = make_run("adaptive", trajectory=hover((0, 0, -1)), wind=_Burst(0.3, speed, vehicle=900), sim=sim)
    ref, nat = _fly(run, native=False, B=1100), _fly(run, native=True, B=1100)
    _assert_same(ref, nat)
    s = nat.summary
    assert (s.status != "ok").sum() == 1 and s.status[900] == ("failed" if np.isnan(speed) else "diverged")
    # periods 0-149 natively, and 150 too when only its plant step failed; then Python (a vehicle stopped)
    assert nat.timing.native_steps == (150 if np.isnan(speed) else 151)


@pytest.mark.slow
def test_progress_is_reported_as_the_period_by_period_loop_reports_it():
    sim = SimParams(duration=0.6, transient=0.1, backend="compiled", log_every=0)
    run = make_run("geometric", trajectory=figure8(), wind=make_wind(None), sim=sim)
    seen = {True: [], False: []}
    for native in (False, True):
        _fly(run, native, progress=seen[native].append)
    # 300 periods, a tick every 3: periods 0, 3, ..., 297
    assert seen[True] == seen[False] == [k / 300 for k in range(0, 300, 3)]


@pytest.mark.parametrize(
    "traj",
    [figure8(), circle(radius=2.0, period=7.0), lissajous(), helix(), hover((1, 2, -3)), step(),
     figure8(yaw=0.4)],
    ids=["figure8", "circle", "lissajous", "helix", "hover", "step", "figure8-yaw"],
)  # fmt: skip
def test_a_reference_window_equals_the_calls_it_replaces(traj):
    dt = 1 / 500
    ks = np.arange(3, 3 + 700)
    xd, b1d = reference_window(traj, ks * dt)
    for i, k in enumerate(ks):
        x1, b1 = traj(int(k) * dt)  # exactly how Flight.step evaluates it
        np.testing.assert_array_equal(xd[i], x1.numpy())
        np.testing.assert_array_equal(np.broadcast_to(b1d, (len(ks), 3, 3))[i], b1.numpy())


def test_a_turning_heading_is_evaluated_per_time():
    from quadnn.trajectory import Sinusoid

    traj = Sinusoid(amplitude=(1.0, 0, 0), omega=(1.0, 0, 0), heading=Heading(0.1, 0.5))
    assert traj.window(np.zeros(2)) is None  # its torch path, not a numpy copy of it
    xd, b1d = reference_window(traj, np.array([0.0, 0.25]))
    np.testing.assert_array_equal(b1d[1], traj(0.25)[1].numpy())
    assert b1d.shape == (2, 3, 3)


@pytest.mark.parametrize(
    "spec",
    [
        None,
        {"kind": "constant", "velocity": [8.0, 1.0, 0.0]},
        {"kind": "gust", "amplitude": [3.0, -1.0, 0.5], "start": 0.1, "duration": 0.4},
        {"kind": "sinusoid", "amplitude": [1.0, 0.5, 0.2], "frequency": [0.7, 0.3, 2.0]},
        {"kind": "dryden", "severity": "moderate"},
        [{"kind": "constant", "velocity": [8.0, 0, 0]}, {"kind": "dryden"}, {"kind": "gust", "start": 0.2}],
    ],
    ids=["none", "constant", "gust", "sinusoid", "dryden", "sum"],
)
def test_a_wind_window_equals_the_calls_it_replaces(spec):
    model, dt, B = make_wind(spec), 1 / 500, 3
    one = model.sampler(dt, [np.random.default_rng(s) for s in range(B)])
    many = model.sampler(dt, [np.random.default_rng(s) for s in range(B)])
    # windows of uneven lengths across Dryden's refill (2048 periods for 3 vehicles) and the gust
    got, k = [], 0
    for n in (5, 300, 1800, 100, 900):
        got.append(wind_window(many, (k + np.arange(n)) * dt))
        k += n
    got_all = np.concatenate(got)
    want = np.stack([one(k * dt) for k in range(k)])
    np.testing.assert_array_equal(got_all, want)
    assert got_all.shape == (k, B, 3)


def test_wind_drawn_ahead_reaches_the_loop_in_period_order():
    model, dt = make_wind({"kind": "dryden"}), 1 / 500
    calls = model.sampler(dt, [np.random.default_rng(1)])
    ahead = WindAhead(model.sampler(dt, [np.random.default_rng(1)]))
    want = [calls(k * dt) for k in range(40)]
    np.testing.assert_array_equal(ahead.window(0, dt, 10), np.stack(want[:10]))
    ahead.used(4)  # four flown natively, the fifth by a Python step, then a window again
    np.testing.assert_array_equal(ahead(4, 4 * dt), want[4])
    np.testing.assert_array_equal(ahead.window(5, dt, 20), np.stack(want[5:25]))
    ahead.used(20)
    np.testing.assert_array_equal(ahead(25, 25 * dt), want[25])  # nothing ahead: drawn now
    ahead.window(26, dt, 3)
    with pytest.raises(AssertionError, match="drawn ahead from period 26, asked for 27"):
        ahead(27, 27 * dt)


def test_the_native_loop_applies_to_the_compiled_backend_only():
    from quadnn.compiled.native_loop import NativeLoopUnavailableError

    for B in (1, 2):
        run = make_run("geometric", sim=SimParams(duration=0.02, transient=0.0, backend="eager"))
        with BatchPlant(B, fmu_path=run.plant.path(), params=run.plant.params) as plant:
            flight = Flight(run, plant, list(range(B)), np.zeros((B, 3)))
            with pytest.raises(NativeLoopUnavailableError, match="not the compiled backend"):
                NativeLoop(flight)
            assert flight.fly().timing.native_steps == 0
    assert WINDOW <= 256  # a window stays within one chunk of the metrics' history (256 rows)


@pytest.mark.slow
def test_a_batch_in_which_some_vehicles_stop_flies_as_the_python_loop_flies_it():
    # a tight envelope (starts 5 cm std off the trajectory, gusts, against 15 cm): one of the 16 stops
    # at 0.756 s, in period 378; the native loop hands that period to Python, which flies the rest
    sim = SimParams(duration=0.9, transient=0.2, backend="compiled", max_position_error=0.15, seed=2)
    run = make_run("adaptive", trajectory=figure8(), wind=PAPER_WIND.model(), sim=sim)
    ref, nat = _fly(run, native=False, B=16), _fly(run, native=True, B=16)
    _assert_same(ref, nat)
    status = nat.summary.status
    assert (status == "diverged").sum() == 1 and nat.summary.t_end.min() == pytest.approx(0.756)
    assert nat.timing.native_steps == 378


@pytest.mark.slow
def test_events_and_motor_lag_fly_bit_for_bit_in_the_native_loop():
    # a lagged vehicle with a rotor fault at 0.3 s and a payload at 0.5 s: the C loop's windows end at
    # each event's period, the event is set through the plant's public set, and the flight is the
    # Python loop's to the bit, every period still flown in C
    sim = SimParams(duration=0.9, transient=0.2, backend="compiled", log_every=1, seed=5)
    events = [Event(t=0.3, set={"eta_3": 0.7}), Event(t=0.5, set={"m": 5.2, "J_33": 0.16})]
    run = make_run("adaptive", trajectory=figure8(), wind=PAPER_WIND.model(), sim=sim,
                   vehicle=Vehicle(tau_up=0.05, tau_down=0.05), events=events)  # fmt: skip
    ref, nat = _fly(run, native=False), _fly(run, native=True)
    assert nat.timing.native_steps == 450
    _assert_same(ref, nat)
    assert (nat.timeseries["plant_m"].iloc[250:] == 5.2).all() and nat.timeseries["plant_m"].iloc[249] == 4.34
