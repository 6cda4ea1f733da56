"""The IMU model (quadnn/sensors/imu.py): its noise against the Allan deviation's closed forms, its
specific force against the FMU, and its draws per vehicle."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import lfilter

from quadnn import layout
from quadnn.plant import Plant
from quadnn.sensors import ADIS16448, Imu, ImuAxis, ImuParams, allan_deviation
from quadnn.sensors.imu import _Noise, gauss_markov


def _gyro_series(axis: ImuAxis, rate: float, n: int, seed: int = 0) -> np.ndarray:
    imu = Imu(ImuParams(gyro=axis, rate=rate), [np.random.default_rng(seed)])
    return imu.noise(n)[0][:, 0, 0]  # one vehicle, axis 1


@pytest.mark.slow
def test_white_noise_has_the_density_at_one_second_and_slope_minus_a_half():
    # N = 3.39e-4 rad/s/sqrt(Hz) at 200 Hz for 2^18 samples (1311 s): sigma(tau) = N / sqrt(tau). At tau = 1 s
    # the estimate averages ~1300 independent clusters: relative standard error ~1/sqrt(2 * 1300) = 2 %
    # (seeds 0-7 measured: 0.966-1.019 of N, std 1.5 %), so 6 % is three of them; the slope over two
    # decades is then within +-0.03 of -1/2
    N = ADIS16448.gyro.noise_density
    x = _gyro_series(ImuAxis(noise_density=N), 200.0, 1 << 18)
    taus = np.array([0.1, 1.0, 10.0])
    ad = allan_deviation(x, 1 / 200.0, taus)
    assert ad[1] == pytest.approx(N, rel=0.06)
    slope = np.polyfit(np.log(taus), np.log(ad), 1)[0]
    assert slope == pytest.approx(-0.5, abs=0.03)


@pytest.mark.slow  # 2^20 samples: ~9 s
def test_a_bias_random_walk_has_its_density_and_slope_plus_a_half():
    # K = 3.88e-5 rad/s^2/sqrt(Hz), pure random walk (tau_b = inf), 10 Hz, 2^20 samples (29 h):
    # sigma(tau) = K sqrt(tau / 3). At tau = 100 s: over seeds 0-7 the estimate / closed form was
    # 0.967-1.019 (std 1.8 %, mean 0.992); 6 % is ~3 standard deviations
    K = ADIS16448.gyro.random_walk
    x = _gyro_series(ImuAxis(random_walk=K), 10.0, 1 << 20, seed=1)
    taus = np.array([10.0, 100.0, 1000.0])
    ad = allan_deviation(x, 0.1, taus)
    assert ad[1] == pytest.approx(K * math.sqrt(100.0 / 3.0), rel=0.06)
    slope = np.polyfit(np.log(taus), np.log(ad), 1)[0]
    assert slope == pytest.approx(0.5, abs=0.1)


def test_the_gauss_markov_bias_settles_at_its_stationary_spread():
    # b' = -b / tau + K w has the stationary standard deviation K sqrt(tau / 2); 400 vehicles after
    # 10 tau (the start's weight exp(-20) gone): their spread within 3 standard errors (1/sqrt(2*1200))
    K, tau = 6.0e-3, 3.0
    imu = Imu(ImuParams(accel=ImuAxis(random_walk=K, bias_correlation_time=tau), rate=20.0),
              [np.random.default_rng(s) for s in range(400)])  # fmt: skip
    imu.noise(600)
    b = imu.biases[1]
    assert b.std() == pytest.approx(K * math.sqrt(tau / 2.0), rel=3 / math.sqrt(2 * b.size))


def test_the_turn_on_bias_has_its_sigma_across_vehicles():
    imu = Imu(ADIS16448, [np.random.default_rng(s) for s in range(2000)])
    g, a = imu.biases
    assert g.std() == pytest.approx(0.0087, rel=3 / math.sqrt(2 * g.size))  # 6000 draws: 0.9 % standard error
    assert a.std() == pytest.approx(0.196, rel=3 / math.sqrt(2 * a.size))


def test_a_vehicle_measures_the_same_in_a_batch_as_alone():
    state = (np.zeros((1, 3)), np.eye(3)[None], np.array([[0.1, -0.2, 0.3]]), np.zeros((1, 3)))
    alone = Imu(ADIS16448, [np.random.default_rng(42)])
    batch = Imu(ADIS16448, [np.random.default_rng(s) for s in (7, 42, 9)])
    for _ in range(5):
        m1 = alone.measure(*state)
        m3 = batch.measure(*(np.repeat(x, 3, axis=0) for x in state))
        assert np.array_equal(m1[0][0], m3[0][1]) and np.array_equal(m1[1][0], m3[1][1])


@pytest.mark.parametrize("tau", [300.0, math.inf], ids=["gauss_markov", "random_walk"])
def test_a_vehicles_bias_is_the_same_bits_alone_and_in_a_batch(tau):
    # quadnn.sensors.imu._Noise draws per vehicle and runs b_{k+1} = phi b_k + drive_k over the batch
    # in one C loop: vehicle 42 alone and in a batch of 65 must draw the same bias, bit for bit, over
    # windows of uneven sizes (as the loops ask)
    axis = ImuAxis(noise_density=4e-3, random_walk=6e-3, bias_correlation_time=tau, turn_on_bias_sigma=0.2)
    seeds = [42, *range(64)]
    alone, batch = (_Noise(axis, 0.002, [np.random.default_rng(s) for s in ss]) for ss in ([42], seeds))
    for n in (1, 7, 256, 3):
        (b1, w1), (bn, wn) = alone.parts(n), batch.parts(n)
        assert np.array_equal(b1[:, 0], bn[:, 0]) and np.array_equal(w1[:, 0], wn[:, 0])
    assert np.array_equal(alone.bias[0], batch.bias[0])
    assert np.abs(b1[-1, 0] - b1[0, 0]).max() > 0  # the bias moves: the check has teeth


@pytest.mark.parametrize("B", [1, 3, 64, 1000])
def test_the_c_bias_recursion_is_numpys_step_and_scipys_lfilter_to_the_bit(B):
    # references: numpy's phi * b + d step by step (the definition), and scipy's lfilter with
    # b = [1], a = [1, -phi], zi = phi b_0 (its direct form II transposed: y_k = d_k + phi y_{k-1},
    # one rounding per product and sum, what the recursion replaced on 2026-12-24)
    rng = np.random.default_rng(B)
    phi, drive, b0 = (
        math.exp(-0.002 / 300.0),
        1e-4 * rng.standard_normal((257, B, 3)),
        0.02 * rng.standard_normal((B, 3)),
    )
    state = b0.copy()
    got = gauss_markov(phi, state, drive)
    want, b = np.empty_like(drive), b0.copy()
    for k in range(len(drive)):
        want[k], b = b, phi * b + drive[k]
    assert np.array_equal(got, want) and np.array_equal(state, b)
    nxt, _ = lfilter([1.0], [1.0, -phi], drive, axis=0, zi=(phi * b0)[None])
    assert np.array_equal(got[1:], nxt[:-1]) and np.array_equal(state, nxt[-1])
    assert np.abs(got[-1] - got[0]).max() > 1e-4  # it moved
    with pytest.raises(ValueError, match="not \\(n, "):  # a drive of another batch: refused, not read past its end
        gauss_markov(phi, state, drive[..., :2])
    with pytest.raises(ValueError, match="C-contiguous"):  # a view would not receive the new state
        gauss_markov(phi, np.zeros((B, 6))[:, ::2], drive)


def test_the_specific_force_is_the_fmus_acceleration_less_gravity_in_the_body_frame(fmu_path):
    # noise off, IMU at the centre of mass: R^T (dv/dt - g e3) with dv/dt the FMU's own der(v) must be
    # the non-gravitational force per mass, R^T (F - m g e3) / m, from the FMU's force output (to round-off);
    # level hover with the simplified rotors: (0, 0, -4 C'_T w^2 / m)
    imu = Imu(ImuParams(), [np.random.default_rng(0)])
    with Plant(fmu_path) as p:
        p.reset(Omega0=[0.4, -0.3, 0.2])
        names = [f"der(v_{i})" for i in "123"] + [f"der(Omega_{i})" for i in "123"] + ["F_1", "F_2", "F_3"]
        for _ in range(40):
            out = p.step([900.0, 870.0, 910.0, 860.0], [6.0, -2.0, 1.0], 0.002)
        x, v, R, Omega = layout.state_parts(out)
        d = p.get(names)
    f = imu.specific_force(d[None, :3], R[None], Omega[None], d[None, 3:6])[0]
    F = d[6:]
    expected = R.T @ ((F - 4.34 * 9.81 * np.array([0.0, 0.0, 1.0])) / 4.34)
    np.testing.assert_allclose(f, expected, rtol=0, atol=1e-12)
    with Plant(fmu_path, params={"aero": False}) as p:
        out = p.reset()
        C, w = p.get(["C_T_prime", "omega_hover"])
        a = p.get([f"der(v_{i})" for i in "123"])
    x, v, R, Omega = layout.state_parts(out)
    f = imu.specific_force(a[None], R[None], Omega[None], np.zeros((1, 3)))[0]
    np.testing.assert_allclose(f, [0.0, 0.0, -4 * C * w * w / 4.34], rtol=1e-14, atol=1e-14)


def test_an_offset_imu_feels_the_centripetal_acceleration():
    # spinning at w about b3, IMU at r = (0.1, 0, 0) m: Omega x (Omega x r) = (-w^2 0.1, 0, 0), plus gravity
    imu = Imu(ImuParams(position=(0.1, 0.0, 0.0)), [np.random.default_rng(0)])
    w = 3.0
    f = imu.specific_force(np.zeros((1, 3)), np.eye(3)[None], np.array([[0.0, 0.0, w]]), np.zeros((1, 3)))[0]
    np.testing.assert_allclose(f, [-w * w * 0.1, 0.0, -9.81], rtol=1e-15)
