"""Wind models: closed forms, Dryden variance (exact) and spectra (statistical), seeding."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov, solve_discrete_lyapunov

from quadnn.wind import WIND_MODELS, Dryden, make_wind
from quadnn.wind.dryden import FT, KT, discretize, low_altitude_scales, state_space


def _rngs(n: int, seed: int = 0):
    return [np.random.default_rng(seed + i) for i in range(n)]


def _series(model, dt: float, steps: int, n: int, seed: int = 0) -> np.ndarray:
    s = model.sampler(dt, _rngs(n, seed))
    return np.stack([s(k * dt) for k in range(steps)])  # (steps, n, 3)


@pytest.mark.parametrize("spec", ["mil-f-8785c", "mil-hdbk-1797"])
@pytest.mark.parametrize("axis", ["u", "v", "w"])
def test_dryden_filter_variance_is_sigma_squared_for_any_step(spec, axis):
    sigma, L, V = 1.7, 40.0, 6.0
    A, B, C = state_space(sigma, L, V, axis, spec)
    # continuous: unit one-sided PSD white noise has intensity pi
    P = solve_continuous_lyapunov(A, -math.pi * B @ B.T)
    assert (C @ P @ C.T).item() == pytest.approx(sigma**2, rel=1e-12)
    for dt in (1e-3, 2e-2, 0.5):  # exact discretisation: no RMS loss at large steps
        Ad, Qd = discretize(A, B, dt)
        Pd = solve_discrete_lyapunov(Ad, Qd)
        assert (C @ Pd @ C.T).item() == pytest.approx(sigma**2, rel=1e-9)


def test_low_altitude_scales_match_the_mil_f_8785c_formulas():
    # h = 100 ft, W20 = 30 kt: sigma_w = 3 kt, k = 0.177 + 0.0823
    (su, sv, sw), (Lu, Lv, Lw) = low_altitude_scales(100 * FT, 30 * KT)
    k = 0.2593
    assert sw == pytest.approx(3 * KT, rel=1e-12)
    assert su == pytest.approx(3 * KT / k**0.4, rel=1e-12) and sv == su
    assert Lw == pytest.approx(100 * FT, rel=1e-12)
    assert Lu == pytest.approx(100 / k**1.2 * FT, rel=1e-12) and Lv == Lu
    assert 2.64 < su < 2.66 and 153 < Lu < 155  # worked by hand: 2.648 m/s, 505 ft


@pytest.mark.slow
@pytest.mark.parametrize("dt", [0.005, 0.05])
def test_dryden_rms_and_correlation_statistically(dt):
    sigma, L, V = np.array([2.0, 1.5, 1.0]), np.array([20.0, 20.0, 5.0]), 10.0
    model = Dryden(sigma=sigma, L=L, airspeed=V)
    x = _series(model, dt, int(round(60 / dt)), 400)  # 400 vehicles x 60 s: 12,000 T_u
    uvw = x @ model.frame()  # back to (u, v, w): the frame is orthonormal
    uvw[..., 2] *= 1  # w sign is irrelevant for second moments
    rms = uvw.std(axis=(0, 1))
    np.testing.assert_allclose(rms, sigma, rtol=0.03)  # std error of an RMS ~ sqrt(T_c/2T) ~ 1 %
    xi = np.array([0.5, 1.0, 2.0])
    lags = np.round(xi * L[0] / V / dt).astype(int)
    u, v = uvw[..., 0], uvw[..., 1]
    ru = np.array([(u[:-k] * u[k:]).mean() for k in lags]) / sigma[0] ** 2
    rv = np.array([(v[:-k] * v[k:]).mean() for k in lags]) / sigma[1] ** 2
    xi_eff = lags * dt * V / L[0]
    np.testing.assert_allclose(ru, np.exp(-xi_eff), atol=0.04)  # H_u: R(tau) = exp(-V tau / L)
    np.testing.assert_allclose(rv, np.exp(-xi_eff) * (1 - xi_eff / 2), atol=0.04)  # 8785C lateral


def test_dryden_is_seeded_per_vehicle():
    model = Dryden(severity="light")
    a = _series(model, 0.01, 300, 3, seed=5)
    b = _series(model, 0.01, 300, 3, seed=5)
    np.testing.assert_array_equal(a, b)
    alone = _series(model, 0.01, 300, 1, seed=6)  # vehicle 1 of the batch had seed 6
    np.testing.assert_allclose(a[:, 1], alone[:, 0], rtol=1e-13, atol=1e-14)  # BLAS order differs by batch
    assert not np.allclose(a[:, 0], a[:, 2])


def test_dryden_series_does_not_depend_on_the_refill_chunk(monkeypatch):
    """Big batches refill the filter in shorter chunks (quadnn.wind.dryden.CHUNK_VALUES bounds the
    memory); each vehicle's series must not change: 2,100 periods cross the 2,048-period refill."""
    from quadnn.wind import dryden

    model = Dryden(severity="moderate")
    long_chunks = _series(model, 0.002, 2100, 3, seed=2)  # 2048 periods per refill
    monkeypatch.setattr(dryden, "CHUNK_VALUES", 3 * 5 * 20)  # 3 vehicles x 5 filter states: 20 periods
    short_chunks = _series(model, 0.002, 2100, 3, seed=2)
    np.testing.assert_array_equal(short_chunks, long_chunks)


def test_gust_sinusoid_constant_and_sum_closed_forms():
    g = make_wind({"kind": "gust", "amplitude": [4.0, -2.0, 0.0], "start": 1.0, "duration": 2.0})
    s = g.sampler(0.5, _rngs(2))
    np.testing.assert_array_equal(s(0.5), 0.0)
    np.testing.assert_allclose(s(1.5), [[2.0, -1.0, 0.0]] * 2, atol=1e-15)  # quarter: A (1 - cos(pi/2)) / 2
    np.testing.assert_allclose(s(2.0), [[4.0, -2.0, 0.0]] * 2, atol=1e-15)  # middle: the amplitude
    np.testing.assert_array_equal(s(3.5), 0.0)
    w = make_wind(
        [
            {"kind": "constant", "velocity": [5, 0, 0]},
            {"kind": "sinusoid", "amplitude": [0, 1, 0], "frequency": [0, 0.25, 0]},
        ]
    )
    np.testing.assert_allclose(w.sampler(0.1, _rngs(1))(1.0), [[5.0, 1.0, 0.0]], atol=1e-15)  # sin(pi/2)


def test_csv_profile_interpolates_and_holds_the_ends(tmp_path):
    path = tmp_path / "wind.csv"
    path.write_text("t,vw_1,vw_2,vw_3\n0,0,0,0\n2,4,-2,1\n4,4,0,1\n")
    s = make_wind({"kind": "csv", "path": str(path)}).sampler(0.1, _rngs(1))
    np.testing.assert_allclose(s(1.0), [[2.0, -1.0, 0.5]])
    np.testing.assert_allclose(s(10.0), [[4.0, 0.0, 1.0]])
    bad = tmp_path / "bad.csv"
    bad.write_text("time,u\n0,1\n")
    with pytest.raises(ValueError, match="missing columns"):
        make_wind({"kind": "csv", "path": str(bad)})


def test_unknown_kind_and_arguments_are_named():
    with pytest.raises(KeyError, match="dryden"):
        make_wind({"kind": "hurricane"})
    with pytest.raises(TypeError, match="allowed arguments"):
        make_wind({"kind": "constant", "speed": 3})
    assert {"none", "constant", "gust", "sinusoid", "dryden", "csv"} <= set(WIND_MODELS)
