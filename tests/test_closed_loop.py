"""The closed loop through the FMU: convergence, batch == looped, divergence handling, the paper's claim."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import torch

from flights import make_run
from quadnn.config import GustConf, WindConf
from quadnn.params import ConfigError, SimParams, Vehicle
from quadnn.simulation import fly
from quadnn.trajectory import figure8, lissajous
from quadnn.wind import make_wind


def _cols(ts):
    return [c for c in ts.columns if c != "vehicle"]


def _ex_norm(ts):
    return np.sqrt(ts.ex_1**2 + ts.ex_2**2 + ts.ex_3**2)


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["geometric", "adaptive"])
def test_converges_within_1cm_when_the_plant_equals_the_model(controller):
    # wind off and aero off: the FMU then integrates exactly the controller's model (eqs. E1-E4).
    # Start 0.37 m off the trajectory; the position network learns from that transient and its
    # sigma-modification leaks the learnt estimate away (rate kappa gamma_w = 0.02/s), so the
    # adaptive controller takes longer than the plain one: both are within 1 cm after 20 s. (Compiled
    # backend: the one-vehicle artifacts other tests build; 25 s eager would take ~40-80 s.)
    run = make_run(
        controller,
        trajectory=figure8(center=(0, 0, -2), size=1.0, period=10.0),
        wind=make_wind(None),
        sim=SimParams(duration=25.0, transient=20.0, x0_offset=(0.3, -0.2, 0.1), backend="compiled"),
        aero=False,
    )
    res = fly(run)
    ts = res.timeseries
    assert res.summary.status.iloc[0] == "ok"
    assert _ex_norm(ts[ts.t < 1.0]).max() > 0.3  # it did start off the trajectory
    assert _ex_norm(ts[ts.t >= 20.0]).max() < 0.01
    assert res.summary.max_ex.iloc[0] < 0.01


@pytest.mark.slow
def test_the_summary_metrics_are_the_logged_errors_reduced():
    # rmse_ex and mean_ex (the metric of Neural-Fly's flights) from the online sums equal the same
    # reductions of the logged |x - x_d| over t >= sim.transient (to rounding: another summation order)
    sim = SimParams(duration=2.0, transient=0.5, x0_offset=(0.1, 0.0, 0.0))
    run = make_run("geometric", wind=make_wind(None), sim=sim)
    res = fly(run)
    ts = res.timeseries
    # periods k with t_k in [0.5, 2): the log's last row is the state after the last period, in no metric
    ex = _ex_norm(ts[(ts.t >= 0.5 - 1e-9) & (ts.t < 2.0 - 1e-9)]).to_numpy()
    assert 0.01 < ex.mean() < 0.1  # the offset is still being taken out: a value that tells the two apart
    np.testing.assert_allclose(res.summary.mean_ex.iloc[0], ex.mean(), rtol=1e-12)
    np.testing.assert_allclose(res.summary.rmse_ex.iloc[0], np.sqrt((ex**2).mean()), rtol=1e-12)
    np.testing.assert_allclose(res.summary.max_ex.iloc[0], ex.max(), rtol=1e-12)


@pytest.mark.slow
def test_a_batch_of_16_vehicles_equals_16_single_runs():
    rng = np.random.default_rng(0)
    sizes = torch.from_numpy(rng.uniform(0.5, 2.0, size=(16, 3)))
    sizes[:, 2] = 0.2
    offsets = rng.normal(scale=0.2, size=(16, 3))
    seeds = list(range(100, 116))
    wind = WindConf(speed=6.0, turbulence="light", gust=GustConf(start=0.3, duration=0.4)).model()
    sim = SimParams(duration=0.8, transient=0.2)
    run = make_run("adaptive", wind=wind, sim=sim)
    batch = fly(replace(run, trajectory=lissajous(amplitude=sizes)), batch=16, seeds=seeds, x0_offsets=offsets)
    cols = _cols(batch.timeseries)
    for i in (0, 5, 15):  # three of the sixteen, alone (all sixteen: same code path, 3x the test time)
        one = fly(replace(run, trajectory=lissajous(amplitude=sizes[i])), seeds=[seeds[i]], x0_offsets=offsets[i])
        a = batch.timeseries[batch.timeseries.vehicle == i][cols].to_numpy(float)
        b = one.timeseries[cols].to_numpy(float)
        # the batch reorders floating-point reductions (a few ulps); 1e-9 is far below any
        # physical scale. Until a rotor reaches omega_min = 0: there omega = sqrt(T / C_T) turns
        # an ulp of the commanded thrust into ~1e-5 rad/s, and the plant's blade-element forces,
        # linear in omega, carry that on (~1e-5 relative, vehicle 0 here). From that period on
        # the runs are compared as two physically equal flights: omega to 1e-4 rad/s, the rest to 1e-4
        omega = [k for k, c in enumerate(cols) if c.startswith("omega_")]
        touch = np.nonzero((np.minimum(a[:, omega], b[:, omega]) < 1e-3).any(1))[0]
        k = touch[0] if touch.size else len(a)
        np.testing.assert_allclose(a[:k], b[:k], rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(a[k:, omega], b[k:, omega], rtol=0, atol=1e-4)
        np.testing.assert_allclose(a[k:], b[k:], rtol=1e-4, atol=1e-4)
        tol = {"rel": 1e-9, "abs": 1e-12} if k == len(a) else {"rel": 1e-4, "abs": 1e-6}
        for col in ("rmse_ex", "max_ex", "rmse_eR", "final_norm_W1", "final_norm_V2"):
            assert batch.summary[col].iloc[i] == pytest.approx(one.summary[col].iloc[0], **tol)
    assert batch.summary.rmse_ex.nunique() == 16  # sixteen different vehicles


@pytest.mark.slow
def test_a_batch_split_over_processes_equals_one_process():
    # each vehicle depends on its own seed only, so where it is flown does not matter; the group
    # size changes only the order of BLAS/torch reductions (see the batch test): 1e-9
    wind = WindConf(speed=6.0, turbulence="light").model()
    sim = SimParams(duration=0.3, transient=0.1)
    run = make_run(trajectory=figure8(), wind=wind, sim=sim)
    one, split = (fly(run, batch=3, seeds=[7, 8, 9], workers=w) for w in (1, 2))
    cols = _cols(one.timeseries)
    a, b = (r.timeseries[cols].to_numpy(float) for r in (split, one))
    np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9)
    np.testing.assert_array_equal(split.summary.vehicle, [0, 1, 2])
    np.testing.assert_array_equal(split.summary.seed, [7, 8, 9])
    for col in ("rmse_ex", "max_ex", "final_norm_W1"):
        np.testing.assert_allclose(split.summary[col], one.summary[col], rtol=1e-9)
    assert split.summary.rmse_ex.nunique() == 3


@pytest.mark.slow
def test_runs_are_reproducible_bit_for_bit():
    wind = WindConf(speed=8.0, turbulence="light").model()
    run = make_run(trajectory=figure8(), wind=wind, sim=SimParams(duration=0.5, transient=0.1, seed=3))
    runs = [fly(run) for _ in range(2)]
    a, b = (r.timeseries[_cols(r.timeseries)].to_numpy(float) for r in runs)
    np.testing.assert_array_equal(a, b)
    vw = runs[0].timeseries[["vw_1", "vw_2", "vw_3"]]  # the wind fed to the FMU is logged
    assert 6.0 < vw.vw_1.mean() < 10.0 and vw.vw_1.std() > 0.05 and vw.vw_2.std() > 0.05


def test_a_diverging_run_is_stopped_marked_and_keeps_its_log():
    weak = Vehicle(omega_max=500.0)  # 4 C'_T 500^2 = 13.7 N < m g = 42.6 N: it falls
    sim = SimParams(duration=10.0, transient=1.0, max_position_error=2.0, start_on_trajectory=False)
    with pytest.raises(ConfigError, match=r"needs 880.8 rad/s per rotor to hover"):  # a config cannot ask for it
        make_run("geometric", vehicle=weak, sim=sim)
    run = make_run("geometric", trajectory=figure8(), wind=make_wind(None), sim=sim)
    res = fly(replace(run, vehicle=weak))  # a Run edited after validation flies it all the same
    s = res.summary.iloc[0]
    assert s.status == "diverged" and "position error > 2.0 m" in s.reason
    # free fall with full thrust 13.7 N up: a = g - 13.7/m = 6.65 m/s^2, 2 m in sqrt(2 * 2 / 6.65) = 0.78 s
    assert 0.6 < s.t_end < 1.0
    ts = res.timeseries
    assert ts.t.max() == pytest.approx(s.t_end, abs=2e-3) and len(ts) > 300
    assert ts.saturated.all()  # every step asked for more than omega_max
    assert s.saturation_share == pytest.approx(1.0)


@pytest.mark.slow
def test_saturation_is_logged_when_it_bites():
    # figure-eight peaks need ~47.6 N (|a| = 11 m/s^2 with m = 4.34 kg); 920 rad/s gives 46.5 N
    sim = SimParams(duration=6.0, transient=1.0)
    traj = figure8(size=2.0, period=6.0)
    res = fly(make_run("geometric", vehicle=Vehicle(omega_max=920.0), trajectory=traj, wind=make_wind(None), sim=sim))
    ts = res.timeseries
    assert 0.0 < res.summary.saturation_share.iloc[0] < 1.0
    w = ts[["omega_1", "omega_2", "omega_3", "omega_4"]].to_numpy()
    at_limit = np.isclose(w, 920.0, rtol=0, atol=1e-9) | (w == 0.0)
    sat = ts.saturated.to_numpy()
    assert not (at_limit.any(axis=1) & ~sat).any()  # a rotor at its limit is always flagged
    # flagged iff the rotors do not deliver the commanded [f, M] (the allocation gave some up)
    from quadnn.allocation import allocation_matrix, rotor_positions
    from quadnn.plant import Plant

    with Plant() as p:
        C_T, C_TQ = p.get(["C_T_prime", "C_TQ"])
    B = allocation_matrix(rotor_positions(0.315, -0.007), C_TQ).numpy()
    delivered = (C_T * w**2) @ B.T
    commanded = ts[["f", "M_1", "M_2", "M_3"]].to_numpy()
    short = np.abs(delivered - commanded).max(axis=1) > 1e-9
    np.testing.assert_array_equal(short, sat)
    assert w.max() <= 920.0


@pytest.mark.slow
@pytest.mark.parametrize("speed, bound", [(4.0, 0.9), (12.0, 0.5)])
def test_the_adaptive_controller_beats_the_geometric_for_every_seed(speed, bound):
    # the paper scenario (figure-eight, light turbulence, cross gust) at a low and a high mean
    # wind, five turbulence seeds each: the claim holds seed by seed, not only on average
    # (docs/results.md, "Wind speed sweep": ratios 0.47-0.78 at 4 m/s, 0.29-0.39 at 12 m/s, measured with
    # both controllers' Omega_c from the measured acceleration; the bounds leave ~0.1 of margin)
    wind = WindConf(speed=speed, turbulence="light", gust=GustConf()).model()  # conf/wind/paper.yaml
    traj = figure8(center=(0, 0, -2), size=2.0, period=10.0)
    sim = SimParams(duration=25.0, transient=5.0, log_every=0, backend="compiled")
    seeds = [0, 1, 2, 3, 4]
    rmse = {
        c: fly(make_run(c, trajectory=traj, wind=wind, sim=sim), batch=5, seeds=seeds).summary.rmse_ex.to_numpy()
        for c in ("geometric", "adaptive")
    }
    ratio = rmse["adaptive"] / rmse["geometric"]
    assert (ratio <= bound).all(), ratio


class _NaNAfter:
    """A wind model that breaks at ``t0``: what a buggy user model or a recorded gap would do."""

    def __init__(self, t0: float) -> None:
        self.t0 = t0

    def sampler(self, dt, rngs):
        return lambda t: np.full((len(rngs), 3), np.nan if t >= self.t0 else 1.0)


def test_a_non_finite_wind_is_a_failed_run_not_a_divergence():
    # the plant never saw the NaN: the run stops before the step and is failed (an input error)
    res = fly(make_run("geometric", wind=_NaNAfter(0.2), sim=SimParams(duration=1.0, transient=0.1)))
    s = res.summary.iloc[0]
    assert s.status == "failed" and "non-finite wind at t=0.200 s" in s.reason
    assert s.t_end == pytest.approx(0.2)
    assert np.isfinite(res.timeseries[[f"x_{i}" for i in (1, 2, 3)]].to_numpy()).all()


def test_an_integer_duration_keeps_fractional_stop_times():
    # a config may give sim.duration=4 (an int): stop times and shares must not be truncated
    from quadnn.monitor import DivergenceMonitor

    mon = DivergenceMonitor(2, 1.0, 4, ex_column=0)
    mon.stop([1], 2.594, "test")
    assert mon.t_end.tolist() == [4.0, 2.594]


def test_the_monitor_fast_test_says_fine_exactly_when_neither_check_stops_a_vehicle():
    # DivergenceMonitor.all_fine lets the loop skip check() and check_inputs(); it must be False
    # whenever either would stop a vehicle. Every fault each check knows, one at a time on one of
    # three vehicles in one array, and the clean case (the reference: the checks themselves)
    from quadnn import layout
    from quadnn.monitor import DivergenceMonitor

    rng = np.random.default_rng(7)
    B, n_cmd = 3, 9
    R33 = layout.OUTPUT_INDEX["R_33"]
    out = rng.uniform(-1, 1, (B, len(layout.OUTPUTS)))
    out[:, R33] = 0.9
    block = rng.normal(size=(B, n_cmd))  # the control block: |e_x| in column 3, the command around it
    block[:, 3] = 0.5
    base = {"out": out, "vw": rng.normal(size=(B, 3)), "xd": rng.normal(size=(5, 3)), "block": block}
    faults = [("clean", None, None)]  # (array, entry, value): state, wind, reference, command, envelope
    for v in (np.nan, np.inf, -np.inf):  # (a norm is never -inf: that one only as a vector entry)
        faults += [("out", (1, 4), v), ("vw", (2, 1), v), ("xd", (3, 2), v), ("block", (0, 5), v)]
        faults += [("block", (1, 3), v)] if v != -np.inf else []
    faults += [("block", (2, 3), 1.0 + 1e-12), ("out", (0, R33), -1e-12)]  # just outside; flipped
    for key, where, value in faults:
        arrays = {k: a.copy() for k, a in base.items()}
        if key != "clean":
            arrays[key][where] = value
        mon = DivergenceMonitor(B, 1.0, 10.0, ex_column=3)
        fine = mon.all_fine(arrays["out"], arrays["block"], arrays["vw"], arrays["xd"])
        stopped = [
            *mon.check(0.1, arrays["out"], arrays["block"]),
            *mon.check_inputs(0.1, arrays["vw"], arrays["xd"], arrays["block"]),
        ]
        assert fine == (not stopped), (key, where, value)
        assert fine == (key == "clean"), (key, where, value)  # every fault above stops a vehicle
    # a non-finite diagnostic column (after the states) is not a fault: the loop keeps flying
    arrays = {k: a.copy() for k, a in base.items()}
    arrays["out"][0, layout.N_STATES] = np.nan
    assert DivergenceMonitor(B, 1.0, 10.0, ex_column=3).all_fine(
        arrays["out"], arrays["block"], arrays["vw"], arrays["xd"]
    )
