"""The seam between the world and the flight computer (quadnn/sensing.py): sensors, estimators and
compute delay in the closed loop, against the ideal world, closed forms and the chi-square band."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
import torch
from scipy import stats
from torch.utils._python_dispatch import TorchDispatchMode

from quadnn.config import build, compose_config
from quadnn.estimators.common import whiten
from quadnn.estimators.ekf import N, apply_F, apply_H
from quadnn.params import ConfigError
from quadnn.plant import BatchPlant
from quadnn.simulation import Flight
from quadnn.so3 import hat, rotvec_to_rotmat

#: noise off, every fix at the control rate without latency (the sensors' structure, no randomness)
QUIET = [
    *(f"sensors.imu.{s}.{k}=0" for s in ("gyro", "accel")
      for k in ("noise_density", "random_walk", "turn_on_bias_sigma")),
    "sensors.fix.rate=500", "sensors.fix.latency=0", "sensors.fix.position_sigma=0", "sensors.fix.velocity_sigma=0",
    "sensors.fix.heading_sigma=0",
]  # fmt: skip
HOVER = ["trajectory=hover", "wind=none", "sim.transient=0"]
#: the indoor preset with a delay of 1.5 periods (a whole one from the queue, half of one inside the
#: period: the plant stepped twice, 1 ms each): on the compiled backend, the batched EKF artifact that
#: the bias test and the native-loop test share (its build is ~4 min on the 2-core box; a dropout
#: probability is a value, not structure)
EKF_BATCH = ["sensing=indoor", "sim.dt_internal=0.001", "sim.compute_delay=0.003"]


def _run(*overrides: str):
    return build(compose_config(list(overrides)))


def _fly(run, seeds=(0,), native=False):
    with BatchPlant(len(seeds), fmu_path=run.plant.path(), params=run.plant.params) as plant:
        return Flight(run, plant, list(seeds), np.zeros((len(seeds), 3)), native=native).fly()


@pytest.mark.slow
def test_the_default_is_the_ideal_world_and_unused_sensors_change_nothing():
    # the default config has no sensor, the truth estimator and no delay: the control period is the
    # one of before (no sensing part at all); sensors on the vehicle that the truth estimator does not
    # read (their noise from streams of their own) leave every column of the flight as it was, bit for bit
    base_run = _run("sim.duration=0.4", "sim.transient=0", "wind=gusty")
    assert base_run.sensing.ideal
    base = _fly(base_run).timeseries
    sensed = _fly(_run("sim.duration=0.4", "sim.transient=0", "wind=gusty", "sensors=mocap")).timeseries
    assert {"gyro_1", "fix_x_1", "est_ex_1"} <= set(sensed.columns)
    for c in base.columns:
        np.testing.assert_array_equal(sensed[c].to_numpy(), base[c].to_numpy(), err_msg=c)
    assert np.abs(sensed[["est_ex_1", "est_eR_2"]].to_numpy()).max() == 0.0  # the truth's error is zero


@pytest.mark.slow
@pytest.mark.parametrize("estimator", ["ekf", "complementary"])
def test_with_noise_off_every_estimator_converges_to_the_truth(estimator):
    # noise-free fixes every period pull the estimate onto the truth (the EKF's measurement variance is
    # the 1e-12 floor: errors of order 1e-6 at most); the complementary filter's attitude converges with
    # its time constant 1/(k_P k_a) = 2 s at hover (the accelerometer is gravity there): after 4 s
    ts = _fly(_run(*HOVER, "sim.duration=5", "sensors=mocap", f"estimator={estimator}", *QUIET)).timeseries
    late = ts[ts["t"] >= 4.0]
    assert np.abs(late[[f"est_ex_{i}" for i in "123"]].to_numpy()).max() < 1e-5  # m
    assert np.abs(late[[f"est_ev_{i}" for i in "123"]].to_numpy()).max() < 1e-4  # m/s
    assert np.abs(late[[f"est_eR_{i}" for i in "123"]].to_numpy()).max() < (1e-5 if estimator == "ekf" else 1e-3)


def test_the_compute_delay_holds_each_command_back_by_whole_periods_exactly():
    # instant rotors (the paper vehicle): a rotor's speed at t_{k+1} is the command it held over the
    # period, so with a delay of q periods omega_r(t_{k+1}) = omega(t_{k-q}), to the bit; before the
    # first command arrives the rotors hold their start (hover) speed
    for q in (1, 3):
        ts = _fly(_run(*HOVER, "sim.duration=0.1", f"sim.compute_delay={q * 0.002}", "wind=gusty")).timeseries
        rotor = ts[[f"omega_r_{j}" for j in "1234"]].to_numpy()
        cmd = ts[[f"omega_{j}" for j in "1234"]].to_numpy()
        np.testing.assert_array_equal(rotor[q + 1 :], cmd[: len(cmd) - q - 1])
        np.testing.assert_array_equal(rotor[1 : q + 1], np.broadcast_to(rotor[0], (q, 4)))


@pytest.mark.slow
def test_a_delay_inside_the_period_splits_the_plant_step():
    # 1 ms of delay at 500 Hz with a 1 ms plant step: the rotors end each period on its own command
    # (instant rotors), having flown its first half on the previous one; the flight lies between no
    # delay and a whole period of it
    common = [*HOVER, "sim.duration=0.2", "sim.dt_internal=0.001", "wind=gusty"]
    runs = {d: _fly(_run(*common, f"sim.compute_delay={d}")).timeseries for d in (0.0, 0.001, 0.002)}
    half = runs[0.001]
    np.testing.assert_array_equal(
        half[[f"omega_r_{j}" for j in "1234"]].to_numpy()[1:], half[[f"omega_{j}" for j in "1234"]].to_numpy()[:-1]
    )
    e = {d: np.abs(r["ex_2"].to_numpy()[-1]) for d, r in runs.items()}
    assert e[0.0] != e[0.001] != e[0.002]


@pytest.mark.slow
def test_a_vehicle_measures_and_flies_the_same_in_a_batch_as_alone():
    # its noise is its own stream, bit for bit; its flight equal to round-off (batched linear algebra of
    # 1 and of 2 vehicles rounds differently: 1e-9 relative seen, 1e-6 allowed over 0.3 s)
    run = _run("sim.duration=0.3", "sim.transient=0", "wind=turbulent", "sensing=outdoor")
    np.testing.assert_array_equal(
        run.sensing.start([3, 5]).suite.window(0, 150)[:, 1], run.sensing.start([5]).suite.window(0, 150)[:, 0]
    )
    alone = _fly(run, (5,)).timeseries
    batch = _fly(run, (3, 5)).timeseries
    two = batch[batch["vehicle"] == 1].reset_index(drop=True)
    num = [c for c in alone.columns if c != "vehicle" and alone[c].dtype.kind == "f"]
    assert len(num) > 100
    np.testing.assert_allclose(two[num].to_numpy(), alone[num].to_numpy(), rtol=1e-6, atol=1e-9)


@pytest.mark.slow
def test_the_ekf_is_consistent_over_seeds():
    # NEES of the 9 navigation error states (position, velocity, attitude) over N seeds at hover: the
    # sum over seeds is chi-square with 9 N degrees of freedom if the filter's covariance is its error's;
    # at each of 5 times its mean must lie in the two-sided 95 % band (Bar-Shalom, Li & Kirubarajan
    # 2001, section 5.4). Latency 0 (the compensation is approximate with latency, quadnn/estimators/ekf.py)
    N = 24
    run = _run(*HOVER, "sim.duration=6", "sensors=mocap", "estimator=ekf", "sensors.fix.latency=0")
    ts = _fly(run, tuple(range(N))).timeseries
    lo, hi = stats.chi2.ppf([0.025, 0.975], 9 * N) / N
    inside = 0
    for t in (2.0, 3.0, 4.0, 5.0, 6.0):
        m = ts.loc[np.isclose(ts["t"], t), "nees"].mean()
        inside += lo <= m <= hi
    assert inside >= 4, (lo, hi)  # one of five may fall out at the 95 % level (P(>= 2 out) ~ 2 %)


def test_the_ekf_covariance_by_blocks_is_the_dense_textbook_algebra(monkeypatch):
    # quadnn/estimators/ekf.py applies F and H by their 3x3 blocks; here both are formed densely from
    # the module docstring's definitions (A with -R hat(s'), -R, -hat(w'), -I; bias rows scaled by phi)
    # and the propagation F P F^T + Q and the Joseph update (I-KH) P (I-KH)^T + K R K^T computed as
    # dense products: equal to round-off (1e-12 on entries of order 1-15: float64 sums of 15 terms)
    g = torch.Generator().manual_seed(7)
    B, dt = 5, torch.tensor(0.002, dtype=torch.float64)
    r = lambda *s: torch.randn(*s, generator=g, dtype=torch.float64)  # noqa: E731
    R, sf, w, h = rotvec_to_rotmat(r(B, 3)), r(B, 3) * 9.8, r(B, 3), torch.nn.functional.normalize(r(B, 3), dim=-1)
    L = r(B, N, N)
    P = L @ L.transpose(-1, -2) + torch.eye(N, dtype=torch.float64)  # symmetric positive definite
    phi = torch.cat([torch.ones(9), torch.full((3,), 0.999), torch.full((3,), 0.99)]).double()
    A = torch.zeros(B, N, N, dtype=torch.float64)
    A[:, 0:3, 3:6] = torch.eye(3)
    A[:, 3:6, 6:9], A[:, 3:6, 12:15] = -R @ hat(sf), -R
    A[:, 6:9, 6:9], A[:, 6:9, 9:12] = -hat(w), -torch.eye(3)
    F = (torch.eye(N, dtype=torch.float64) + A * dt) * phi[None, :, None]
    FP = apply_F(P, R, sf, w, dt, phi)
    torch.testing.assert_close(apply_F(FP.transpose(-1, -2), R, sf, w, dt, phi), F @ P @ F.transpose(-1, -2),
                               rtol=1e-12, atol=1e-12)  # fmt: skip
    H = torch.zeros(B, 9, N, dtype=torch.float64)
    H[:, 0:3, 0:3], H[:, 3:6, 3:6], H[:, 6:9, 6:9] = torch.eye(3), torch.eye(3), hat(h)
    torch.testing.assert_close(apply_H(P, h), H @ P, rtol=1e-12, atol=1e-12)
    # the update as _correct writes it (S = L L^T, U = L^-1 H P, w = L^-1 r: P - U^T U and the correction
    # U^T w), in both of whiten's paths, against the dense Joseph form and the dense gain's K r
    Rm = torch.rand(9, generator=g, dtype=torch.float64) + 0.1
    HP = apply_H(P, h)
    S = apply_H(HP.transpose(-1, -2), h) + torch.diag(Rm)
    torch.testing.assert_close(S, H @ P @ H.transpose(-1, -2) + torch.diag(Rm), rtol=1e-12, atol=1e-12)
    res = r(B, 9, 1)
    K = P @ H.transpose(-1, -2) @ torch.linalg.inv(H @ P @ H.transpose(-1, -2) + torch.diag(Rm))
    IKH = torch.eye(N, dtype=torch.float64) - K @ H
    joseph = IKH @ P @ IKH.transpose(-1, -2) + K @ torch.diag(Rm) @ K.transpose(-1, -2)
    b = torch.cat([HP, res], -1)
    eager = whiten(S, b)
    with monkeypatch.context() as m:  # the elementwise path a compiled period takes
        m.setattr(torch.compiler, "is_compiling", lambda: True)
        traced = whiten(S, b)
    for Uw in (eager, traced):
        U, w = Uw[..., :N], Uw[..., N:]
        torch.testing.assert_close(P - U.transpose(-1, -2) @ U, joseph, rtol=1e-12, atol=1e-12)
        torch.testing.assert_close(U.transpose(-1, -2) @ w, K @ res, rtol=1e-12, atol=1e-12)
    torch.testing.assert_close(traced, eager, rtol=1e-13, atol=1e-13)
    assert (F @ P @ F.transpose(-1, -2) - P).abs().max() > 1e-2  # F is not I: the check has teeth


class _Ops(TorchDispatchMode):
    """The aten ops run under it, by name; a ``cond`` (the EKF's update) runs both branches under it,
    so the ops of the one not taken are recorded too."""

    supports_higher_order_operators = True

    def __init__(self) -> None:
        super().__init__()
        self.names: set[str] = set()

    def __torch_dispatch__(self, func, types, args=(), kwargs=None):
        if func is torch.ops.higher_order.cond:
            pred, true_fn, false_fn, operands = args
            with self:
                taken, other = (true_fn, false_fn) if pred else (false_fn, true_fn)
                other(*operands)
                return taken(*operands)
        self.names.add(func.overloadpacket.__name__)
        return func(*args, **(kwargs or {}))


@pytest.mark.parametrize("controller", ["geometric", "geometric_integral", "l1", "adaptive"])
def test_no_control_period_multiplies_matrices_by_a_gemm(controller):
    # a GEMM (mm, bmm, matmul) in a one-vehicle artifact is an extern kernel, and with one AOTInductor
    # gives every intermediate a heap tensor instead of a stack array (quadnn.compiled.aot.STATIC_CONFIGS):
    # the complementary filter's period cost 218 against 30 us a call for two 2x2 products (2026-12-24).
    # Products of small blocks are quadnn.so3.matmul's broadcast and sum; two eager periods of every
    # sensing preset and the complementary filter must run none (the ops recorded under dispatch)
    cases = [["sensing=ideal"], ["sensing=indoor"], ["sensing=outdoor"], ["sensors=mocap", "estimator=complementary"]]
    for case in cases:
        run = _run("experiment=paper_scenario", "sim.duration=0.004", "sim.transient=0", f"controller={controller}",
                   *case)  # fmt: skip
        with _Ops() as ops:
            _fly(run)
        assert "linalg_cross" in ops.names  # the period ran under the recorder (the teeth)
        assert ops.names & {"mm", "bmm", "matmul", "addmm", "baddbmm", "addbmm", "dot", "mv"} == set(), case


@pytest.mark.slow
def test_the_ekf_learns_the_gyro_bias_and_the_vertical_accelerometer_bias():
    # the true biases are the IMU's noise stream, redrawn from the same seed (an independent path:
    # quadnn.sensors.suite.Suite outside the loop); turn-on biases of 0.5 deg/s and 20 mg, per vehicle.
    # Indoors with 3 ms of compute delay, compiled (EKF_BATCH: 20 s of 4 vehicles eager took ~2 min) and
    # on the C loop (the Python loop took ~2 min more; both fly the same bits: the native-loop test below)
    seeds = (0, 1, 2, 3)
    run = _run(*HOVER, "sim.duration=20", *EKF_BATCH, "sim.backend=compiled")
    res = _fly(run, seeds, native=True)
    assert res.timing.native_steps == res.timing.steps
    ts = res.timeseries
    suite = run.sensing.start(list(seeds)).suite
    noise = suite.window(0, int(20 * 500) + 1)[-1]  # (B, n_noise) at t = 20 s: gyro bias 0:3, accel bias 6:9
    last = ts[np.isclose(ts["t"], 20.0)].sort_values("vehicle")
    bg_err = last[[f"bg_hat_{i}" for i in "123"]].to_numpy() - noise[:, 0:3]
    ba_err = last["ba_hat_3"].to_numpy() - noise[:, 8]
    assert np.abs(noise[:, 0:3]).max() > 3e-3  # biases a filter must learn (turn-on sigma 8.7e-3 rad/s)
    assert np.abs(bg_err).max() < 1e-3  # rad/s: within 12 % of the turn-on sigma
    # the vertical accelerometer bias is learnt more slowly (through the velocity fixes): after 20 s each
    # vehicle within a quarter of the turn-on sigma (measured 0.006-0.031 m/s^2 over these seeds)
    assert np.abs(ba_err).max() < 0.05  # m/s^2


@pytest.mark.slow
def test_the_complementary_filters_hover_attitude_error_is_what_its_gain_and_the_noise_predict():
    # white noise only (no bias, noise-free fixes): linearised, roll and pitch errors obey
    # d' = -k d + n_g + k n_a/g with k = k_P k_a, so the stationary variance per axis is
    # sigma_g^2/(2k) + k sigma_a^2/(2 g^2) (quadnn/estimators/complementary.py). Over 4 s after a 4 s
    # start, at 500 Hz, the RMS over 32 vehicles has a statistical spread of a few % (correlation time
    # 1/k = 2 s: ~64 independent samples, as 16 s of 8 vehicles, in 2/5 of the periods: the eager
    # period's cost barely grows with the batch; rms / predicted 0.831, 0.839 with 8 x 16 s, 2026-12-24);
    # 25 % allows for the hover's own small accelerations
    sg, sa, kP, ka, g = 3.3937e-4, 4.0e-3, 1.0, 0.5, 9.81
    quiet_bias = [f"sensors.imu.{s}.{k}=0" for s in ("gyro", "accel") for k in ("random_walk", "turn_on_bias_sigma")]
    fixes = ["sensors.fix.position_sigma=0", "sensors.fix.velocity_sigma=0", "sensors.fix.heading_sigma=0"]
    run = _run(*HOVER, "sim.duration=8", "sensors=mocap", "estimator=complementary", *quiet_bias, *fixes,
               "sensors.fix.latency=0")  # fmt: skip
    ts = _fly(run, tuple(range(32))).timeseries
    late = ts[ts["t"] >= 4.0]
    rms = math.sqrt(np.mean(late[["est_eR_1", "est_eR_2"]].to_numpy() ** 2))
    k = kP * ka
    predicted = math.sqrt(sg**2 / (2 * k) + k * sa**2 / (2 * g**2))
    assert 0.75 * predicted < rms < 1.25 * predicted, (rms, predicted)


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        (["sim.compute_delay=0.003"], "sim.compute_delay"),
        (["sensors=mocap", "sensors.fix.rate=300"], "sensors.fix.rate"),
        (["sensors=mocap", "sensors.fix.rate=1000"], "sensors.fix.rate"),
        (["sensors=mocap", "sensors.imu.rate=200"], "sensors.imu.rate"),
        (["sensors=mocap", "sensors.fix.latency=0.003"], "sensors.fix.latency"),
        (["sensors=mocap", "sensors.imu.gyro.noise_density=-1"], "sensors.imu.gyro.noise_density"),
        (["sensors=mocap", "sensors.fix.dropout=1.0"], "sensors.fix.dropout"),
        (["estimator=ekf"], "estimator.name"),
        (["sensors=mocap", "estimator=kalman"], "estimator"),
        (["sensors=mocap", "estimator=ekf", "+estimator.options.gain=2"], "estimator.options.gain"),
    ],
)
def test_bad_sensing_is_refused_before_flight_naming_the_key(overrides, key):
    with pytest.raises((ConfigError, Exception)) as exc:
        _run(*overrides)
    assert key in str(exc.value), str(exc.value)


# A user's sensor: a barometer (altitude, m up) with white noise, held at its own rate; registered in
# one file named by plugins=[...] and put on the vehicle with sensors.extra.
BARO_PLUGIN = """
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import torch

from quadnn.ranges import check_fields, num
from quadnn.sensors.protocol import SENSORS, sample_periods


@dataclass
class BaroParams:
    rate: float = num(50.0, gt=0)  # Hz
    sigma: float = num(0.1, ge=0)  # m


class BaroState(NamedTuple):
    held: torch.Tensor  # (B, 1)


@SENSORS.register("baro")
class Baro:
    Params = BaroParams
    name = "baro"
    columns = ("baro_alt",)
    n_noise = 2

    def __init__(self, params, control_rate, g=9.81, key="sensors.extra"):
        check_fields(params, key)
        self.params, self.rate = params, params.rate
        self.every = sample_periods(params.rate, control_rate, f"{key}.rate")

    def start(self, rngs):
        self.rngs, self.k = list(rngs), 0

    def noise(self, n):
        w = np.stack([g.standard_normal(n) for g in self.rngs], axis=1) * self.params.sigma
        fresh = ((self.k + np.arange(n)) % self.every == 0).astype(float)
        self.k += n
        return np.stack([w, np.broadcast_to(fresh[:, None], w.shape)], -1)

    def parameters(self):
        return ()

    def initial_state(self, batch):
        return BaroState(torch.zeros(batch, 1, dtype=torch.float64))

    def measure(self, truth, noise, state, p):
        alt = -truth.x[:, 2:3] + noise[:, 0:1]  # e3 down: altitude is -x_3
        held = torch.where(noise[:, 1:2] > 0, alt, state.held)
        return held, BaroState(held)
"""


@pytest.mark.slow
def test_a_sensor_registered_outside_quadnn_measures_in_the_loop(tmp_path):
    # noise off: the barometer reads -x_3 of its last sample, held for 10 periods at 50 Hz (exact);
    # with noise its error has the configured standard deviation (1000 samples: 5 % is 2.2 sigma; 100 from
    # each of 10 vehicles, whose streams are independent, in 2 s: a tenth of one vehicle's 20 s eager)
    f = tmp_path / "baro.py"
    f.write_text(BARO_PLUGIN)
    quiet = _fly(_run(*HOVER, "sim.duration=0.5", f"plugins=[{f}]", "sensors.extra=[{kind: baro, sigma: 0.0}]"))
    ts = quiet.timeseries
    k = np.arange(len(ts))
    np.testing.assert_array_equal(ts["baro_alt"].to_numpy(), -ts["x_3"].to_numpy()[k - k % 10])
    run = _run(*HOVER, "sim.duration=2", f"plugins=[{f}]", "sensors.extra=[{kind: baro, sigma: 0.2}]")
    ts = _fly(run, tuple(range(10))).timeseries
    samples = ts[(np.rint(ts["t"] / 0.002).astype(int) % 10 == 0) & (ts["t"] < 2.0)]  # the periods sampling
    assert len(samples) == 1000
    err = samples["baro_alt"].to_numpy() + samples["x_3"].to_numpy()
    assert abs(err.std() / 0.2 - 1) < 0.05
    with pytest.raises(ConfigError, match=r"sensors\.extra\[0\]\.kind = 'sonar'"):
        _run(f"plugins=[{f}]", "sensors.extra=[{kind: sonar}]")


@pytest.mark.slow
@pytest.mark.parametrize("sensing", ["indoor", "outdoor"])
@pytest.mark.parametrize("variant", ["geometric", "geometric_integral", "adaptive_mlp", "l1"])
def test_every_controller_flies_the_paper_scenario_with_each_sensing_preset(sensing, variant):
    # the paper's wind-rejection scenario (figure eight, 8 m/s with turbulence: experiment=paper_wind) for
    # 6 s; the estimator's position error stays inside its bound: RMS under 3 mm indoors (motion capture
    # at 0.5 mm) and 3 cm outdoors (RTK at 2 cm, 10 Hz, 100 ms), attitude under 0.01 rad. Seed 0, measured
    # 2026-12-24 over 2-6 s (and over 2-10 s, the flight this was before: 8 x ~50 s of the suite, eager):
    # est_rmse_x 0.00031 (0.00031) indoors and 0.0184 (0.0184) outdoors for every controller, est_rmse_R
    # at most 0.0020 (0.0015) indoors and 0.0067 (0.0061) outdoors, rmse_ex at most 0.18 (0.15). A bound
    # for this seed, not for every one: over seeds 0-11 outdoors (geometric) est_rmse_R is 0.0102 +- 0.0026
    # in 2-6 s and 0.0085 +- 0.0022 in 2-10 s (max 0.0145 and 0.0130; seed 0 the lowest at 10 s)
    run = _run("experiment=paper_wind", f"variant={variant}", f"sensing={sensing}", "sim.duration=6",
               "sim.transient=2")  # fmt: skip
    res = _fly(run)
    s = res.summary.iloc[0]
    assert s["status"] == "ok", s["reason"]
    ts = res.timeseries[res.timeseries["t"] >= 2.0]
    ex = np.sqrt((ts[[f"est_ex_{i}" for i in "123"]].to_numpy() ** 2).sum(1).mean())
    assert s["est_rmse_x"] == pytest.approx(ex, rel=1e-12)  # the summary's, from the same rows
    assert s["est_rmse_x"] < (0.003 if sensing == "indoor" else 0.03), s["est_rmse_x"]
    assert s["est_rmse_R"] < 0.01, s["est_rmse_R"]
    assert s["rmse_ex"] < 0.5, s["rmse_ex"]  # m: it tracks (the ideal world's is ~0.1)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("sensing", "B"),
    [(("sensors=mocap", "estimator=complementary", "sim.compute_delay=0.004"), 1),
     ((*EKF_BATCH, "sensors.fix.dropout=0.2"), 3)],
)  # fmt: skip
def test_the_native_loop_flies_sensors_a_filter_and_a_delay_to_the_bit(sensing, B):
    # compiled backend: the C loop (noise windows staged beside the states) against the Python loop,
    # every column equal; the complementary filter on motion capture with two whole periods of delay
    # (one vehicle), and for a batch EKF_BATCH (motion-capture fixes at 100 Hz, 4 ms) with a fifth of
    # them dropped: its whole period of delay comes from the queue (whose delayed command, a view of it,
    # the period returns dense: the C loop takes dense outputs only). One batched case, not two: each
    # batched EKF artifact compiles for ~4 min, and the bias test above flies this one.
    run = _run("sim.duration=1", "sim.transient=0", "wind=gusty", *sensing, "sim.backend=compiled")
    with BatchPlant(B, fmu_path=run.plant.path(), params=run.plant.params) as plant:
        py = Flight(run, plant, list(range(B)), np.zeros((B, 3)), native=False).fly()
    with BatchPlant(B, fmu_path=run.plant.path(), params=run.plant.params) as plant:
        c = Flight(run, plant, list(range(B)), np.zeros((B, 3)), native=True).fly()
    assert c.timing.native_steps == 500
    num = [k for k in py.timeseries.columns if py.timeseries[k].dtype.kind == "f"]
    np.testing.assert_array_equal(c.timeseries[num].to_numpy(), py.timeseries[num].to_numpy())


def test_the_accelerometer_mode_measures_the_true_disturbance():
    # acceleration = accelerometer with the truth estimator reads the FMU's der(v) at t_k, the rotors still
    # on the last command: Delta1_m = m g e3 - f_prev R e3 - m der(v) is then the FMU's own true Delta_1
    # (U'_e - U_e, evaluated at the same point; instant rotors at the allocated speeds) to round-off,
    # where the velocity difference lags by dt/2 (quadnn/controllers/acceleration.py)
    run = _run("sim.duration=0.5", "sim.transient=0", "wind=gusty", "controller=geometric",
               "controller.acceleration=accelerometer")  # fmt: skip
    assert not run.sensing.ideal
    with BatchPlant(1, fmu_path=run.plant.path(), params=run.plant.params) as plant:
        flight = Flight(run, plant, [0], np.zeros((1, 3)), native=False)
        ts = flight.fly().timeseries
        D = flight.control.state.D.numpy()[0]  # the disturbance measured in the last period
    true = ts[[f"Delta1_{i}" for i in "123"]].to_numpy()[-1]
    assert np.abs(true).max() > 1.0  # N: a disturbance worth measuring (8 m/s of gusty wind)
    np.testing.assert_allclose(D, true, rtol=0, atol=1e-9)


@pytest.mark.slow
def test_a_sweep_job_keeps_the_estimators_metrics(tmp_path):
    # the job's summary row (what quadnn-collect tables gather) carries est_rmse_x, est_rmse_R and
    # est_nees_mean as the flight computed them, not only the tracking metrics
    from quadnn.results import run_flight

    cfg = compose_config(["experiment=smoke", "sensing=indoor", "sim.duration=1", "sim.transient=0.2",
                          "figures=false"])  # fmt: skip
    row = run_flight(cfg, tmp_path / "job", progress=False).iloc[0]
    assert row["status"] == "ok", row["reason"]
    ts = pd.read_parquet(tmp_path / "job" / "timeseries.parquet")
    ts = ts[ts["t"] >= 0.2]
    ex = np.sqrt((ts[[f"est_ex_{i}" for i in "123"]].to_numpy() ** 2).sum(1).mean())
    assert row["est_rmse_x"] == pytest.approx(ex, rel=1e-12) and 0 < ex < 0.003
    assert 0 < row["est_rmse_R"] < 0.01 and row["est_nees_mean"] > 0


def test_the_noise_scale_multiplies_every_noise_and_the_filter_follows():
    # sensors.noise_scale = k: each density, random walk, turn-on bias and sigma times k, so the EKF's
    # process and measurement variances (tuned from the sensors) are k^2 times the unscaled ones,
    # to rounding
    from omegaconf import OmegaConf

    from quadnn.estimators.ekf import EkfOptions, ErrorStateEkf
    from quadnn.sensors.suite import SensorsConf

    base = OmegaConf.to_object(compose_config(["sensing=indoor"]).sensors)
    k = 3.0
    built = {s: SensorsConf(imu=base.imu, fix=base.fix, noise_scale=s).build(500.0) for s in (1.0, k)}
    p = {s: ErrorStateEkf(EkfOptions(sigma_bg0=1e-2, sigma_ba0=1e-1), b, 0.002).parameters() for s, b in built.items()}
    for name in ("Q", "Rm"):
        a, b = getattr(p[1.0], name).numpy(), getattr(p[k], name).numpy()
        np.testing.assert_allclose(b, k**2 * a, rtol=1e-9, atol=1e-11)  # Rm has a small variance floor
    assert built[k][1].params.position_sigma == pytest.approx(k * base.fix.position_sigma, rel=1e-15)
    assert built[k][0].params.gyro.turn_on_bias_sigma == pytest.approx(k * base.imu.gyro.turn_on_bias_sigma)
    with pytest.raises(ConfigError, match=r"sensors\.noise_scale = -1"):
        SensorsConf(imu=base.imu, fix=base.fix, noise_scale=-1.0).build(500.0)
