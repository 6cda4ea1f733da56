"""Wind as a field over the airframe (issue 28): the FMU's rotors in their own air, the spatial
models against closed forms and independent references, bad input before flight."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.special import gamma, kv

import reference_model as ref
from flights import make_run
from quadnn.config import build, compose_config
from quadnn.params import ConfigError, SimParams
from quadnn.simulation import fly
from quadnn.wind import WIND_MODELS, Constant, FrozenTurbulence, GustFront, Shear, SpatialField, TabulatedField
from quadnn.wind.field import airframe_points, plant_wind
from quadnn.wind.frozen import kernel_cos

P = ref.Params()
HUBS = P.rotors  # (4, 3) m, body: the default vehicle's rotor positions (docs/model.md section 1)


def _state(R: np.ndarray, x=(0.0, 0.0, 0.0)) -> np.ndarray:
    """A row of plant outputs with position ``x`` and attitude ``R`` (the rest zero), for airframe_points."""
    out = np.zeros((1, 22))
    out[0, 0:3], out[0, 6:15] = x, R.ravel()
    return out


def _evaluate(plant, R, v, W, om, w5):
    """Plant outputs at state (R, v, W) with the field ``w5 (5, 3)`` at the centre and hubs."""
    plant.reset(R0=R, v0=v, Omega0=W)
    vw, dvw = plant_wind(w5[None])
    plant.evaluate(om, vw[0], dvw[0])
    return lambda names: np.array([plant.out[plant.index[n]] for n in names])


def _rot(rng, scale=0.3):
    from scipy.spatial.transform import Rotation

    return Rotation.from_rotvec(rng.normal(size=3) * scale).as_matrix()


# ---------------------------------------------------------------- the plant in a field


def test_each_rotor_flies_in_its_own_air_as_the_per_rotor_reference_predicts(plant):
    # a linear field w(x) = w0 + G x with a random gradient, at a tilted, moving, rotating state:
    # every rotor's thrust, torque, inflow and flapping, the force and the moment equal the
    # independent reference (tests/reference_model.py, rotor j in its hub's wind) to 1e-9, the
    # tolerance of the uniform-wind comparison (test_fmu_physics: the brentq inflow solve)
    rng = np.random.default_rng(28)
    R, v, W, om = _rot(rng), np.array([1.0, -0.5, 0.3]), np.array([0.2, -0.3, 0.1]), [860, 900, 875, 890]
    w0, G = np.array([5.0, -2.0, 0.5]), rng.normal(size=(3, 3)) * 4.0  # 1/s: ~1.3 m/s across an arm
    pts = airframe_points(_state(R), HUBS)[0]  # (5, 3)
    w5 = w0 + pts @ G.T
    out = _evaluate(plant, R, v, W, om, w5)
    U, M, rows = ref.forces(P, np.zeros(3), v, R, W, om, w5[0], hub_wind=w5[1:])
    U_uniform, M_uniform, _ = ref.forces(P, np.zeros(3), v, R, W, om, w5[0])
    assert np.linalg.norm(M - M_uniform) > 0.05  # N m: the gradient matters here
    np.testing.assert_allclose(out(["F_1", "F_2", "F_3"]), U, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(out(["M_1", "M_2", "M_3"]), M, rtol=1e-9, atol=1e-10)
    for q in ("T", "Q", "C_T", "lambda", "alpha"):
        np.testing.assert_allclose(out([f"{q}_{j}" for j in "1234"]), [r[q] for r in rows], rtol=1e-9, err_msg=q)


def test_a_horizontal_shear_across_the_disc_rolls_the_vehicle_toward_the_slower_air(plant):
    # level hover, headwind u1 = u0 + G x2: rotor 4 (at +d_h e2) meets faster air than rotor 2 (at
    # -d_h e2), so more thrust (C_T grows with mu^2, eq. CT); a thrust T at r_j = (0, +-d_h, d_v) with
    # d ~ -e3 gives M_1 = -+T d_h: M_1 ~ d_h (T_2 - T_4) cos(alpha) < 0 (the second-order torque
    # and tilt terms are what is left: within 5 %)
    u0, G, w_h = 6.0, 2.0, 882.0
    pts = airframe_points(_state(np.eye(3)), HUBS)[0]
    w5 = np.zeros((5, 3))
    w5[:, 0] = u0 + G * pts[:, 1]
    out = _evaluate(plant, np.eye(3), np.zeros(3), np.zeros(3), [w_h] * 4, w5)
    T, alpha, M1 = out([f"T_{j}" for j in "1234"]), out([f"alpha_{j}" for j in "1234"]), out(["M_1"])[0]
    assert T[3] > T[1] and M1 < 0
    np.testing.assert_allclose(M1, P.dh * (T[1] - T[3]) * np.cos(alpha[1]), rtol=0.05)
    _, M, _ = ref.forces(P, np.zeros(3), np.zeros(3), np.eye(3), np.zeros(3), [w_h] * 4, w5[0], hub_wind=w5[1:])
    np.testing.assert_allclose(M1, M[0], rtol=1e-9)


def test_the_boundary_layer_on_a_pitched_vehicle_gives_the_reference_moment(plant):
    # the log profile (MIL-HDBK-1797) at the hubs of a vehicle pitched 15 deg nose up: the front
    # rotor is 2 d_h sin(15 deg) = 16 cm higher, in faster air; the moment is the reference's
    from scipy.spatial.transform import Rotation

    R = Rotation.from_euler("y", 15, degrees=True).as_matrix()  # about e2: with e3 down, nose up
    field = Shear(u_ref=8.0, h_origin=1.0)  # 1 m above ground: a steep part of the profile
    pts = airframe_points(_state(R), HUBS)[0]
    w5 = field.velocity(0.0, pts)
    h = 1.0 - pts[:, 2]  # heights above ground
    assert h[1] - h[3] == pytest.approx(2 * P.dh * np.sin(np.radians(15)), rel=1e-12)
    # the front hub (rotor 1) in faster air: u_ref ln(h_1 / h_3) / ln(h_ref / z0) = 0.27 m/s
    np.testing.assert_allclose(w5[1, 0] - w5[3, 0], 8.0 * np.log(h[1] / h[3]) / np.log(6.096 / 0.04572), rtol=1e-12)
    out = _evaluate(plant, R, np.zeros(3), np.zeros(3), [882.0] * 4, w5)
    _, M, _ = ref.forces(P, np.zeros(3), np.zeros(3), R, np.zeros(3), [882.0] * 4, w5[0], hub_wind=w5[1:])
    _, M_centre, _ = ref.forces(P, np.zeros(3), np.zeros(3), R, np.zeros(3), [882.0] * 4, w5[0])
    np.testing.assert_allclose(out(["M_1", "M_2", "M_3"]), M, rtol=1e-9, atol=1e-10)
    assert abs(M[1] - M_centre[1]) > 1e-3  # N m: the hubs' air differs from the centre's


def test_a_gust_front_reaching_the_front_rotor_first_pitches_the_nose_up_by_the_closed_form(plant):
    # an updraft front from ahead (travel -e1), caught with its ramp over the front rotor only: the
    # front rotor's axial inflow mu_z = u_3 / V < 0 raises its C_T (eq. CT, solved here by brentq), the
    # others hover; with no edgewise flow d_j = -e3, so M_2 = d_h (T_1 - T_3) exactly, > 0: nose up
    front = GustFront(amplitude=[0.0, 0.0, -3.0], speed=5.0, travel=[-1.0, 0.0, 0.0], start=1.0, length=0.5)
    t = 1.0 - (P.dh - 0.25) / 5.0  # the leading edge at x1 = -5 (t - 1) = d_h - 0.25: rotor 1 alone is past it
    pts = airframe_points(_state(np.eye(3)), HUBS)[0]
    w5 = front.velocity(t, pts)
    assert w5[1, 2] < -0.5 and np.all(w5[[0, 2, 3, 4]] == 0.0)  # the front rotor alone is in the gust
    w_h = 882.0
    out = _evaluate(plant, np.eye(3), np.zeros(3), np.zeros(3), [w_h] * 4, w5)
    V = w_h * P.rp
    ct_front, _ = ref.inflow(P, 0.0, w5[1, 2] / V)
    ct_calm, _ = ref.inflow(P, 0.0, 0.0)
    T1, T3 = (c * P.rho * P.Ap * V**2 for c in (ct_front, ct_calm))  # eq. Twind
    M2 = out(["M_2"])[0]
    assert M2 > 0.1  # N m, nose up
    np.testing.assert_allclose(M2, P.dh * (T1 - T3), rtol=1e-9)


# ---------------------------------------------------------------- frozen turbulence


def _correlations(model: FrozenTurbulence, lags: np.ndarray, n: int = 4000, seed: int = 1):
    """Ensemble (over ``n`` realisations) correlations of the field along e1 at ``lags`` m, via the
    time it takes the air (advected at 5 m/s along e1) to carry the field past a fixed point:
    ``<u_i(0) u_i(r)> / sigma^2`` for the longitudinal (i = 1) and a transverse (i = 2) component."""
    field = model.field(0.01, [np.random.default_rng([seed, i]) for i in range(n)])
    point = np.zeros((n, 1, 3))
    w0 = field(0.0, point)[:, 0]
    out = []
    for r in lags:
        w = field(r / 5.0, point)[:, 0]  # the air that was r upstream (Taylor: frozen, advected)
        out.append((w0 * w).mean(0) / model.sigma**2)
    return np.array(out), (w0**2).mean(0) / model.sigma**2


def test_frozen_dryden_turbulence_has_its_variance_and_exponential_correlation_along_the_path():
    # Dryden (MIL-F-8785C 3.7.2.2) isotropic: longitudinal f(r) = exp(-r/L), transverse
    # g(r) = f + r f'/2 = (1 - r/(2L)) exp(-r/L) (isotropy, Batchelor 1953 eq. 3.4.16); tolerance 0.06
    # = 3 standard errors of a correlation over 4000 realisations (<= 1.5 / sqrt(4000))
    L = 8.0
    model = FrozenTurbulence(
        sigma=1.5, length=L, spectrum="dryden", modes=64, advection=[5.0, 0.0, 0.0], min_wavelength=0.05
    )  # (0.17 % of the energy cut)
    lags = np.array([0.5, 1.0, 2.0]) * L
    rho, var = _correlations(model, lags)
    np.testing.assert_allclose(var, 1.0, atol=0.07)
    np.testing.assert_allclose(rho[:, 0], np.exp(-lags / L), atol=0.06)
    np.testing.assert_allclose(rho[:, 1], (1 - lags / (2 * L)) * np.exp(-lags / L), atol=0.06)


@pytest.mark.slow
def test_frozen_von_karman_turbulence_has_the_longitudinal_integral_scale():
    # von Karman: f(r) = 2^(2/3) / Gamma(1/3) (r/l)^(1/3) K_1/3(r/l), l = 1.339 L (MIL-F-8785C
    # 3.7.2.1), whose integral from 0 to infinity is L; checked pointwise (0.06: 3 standard errors)
    L = 8.0
    model = FrozenTurbulence(
        sigma=1.0, length=L, spectrum="von_karman", modes=64, advection=[5.0, 0.0, 0.0], min_wavelength=0.05
    )  # (1.2 % of the energy cut)
    lags = np.array([0.25, 0.5, 1.0, 2.0]) * L
    rho, var = _correlations(model, lags)
    ell = 1.339 * L
    f = 2 ** (2 / 3) / gamma(1 / 3) * (lags / ell) ** (1 / 3) * kv(1 / 3, lags / ell)
    np.testing.assert_allclose(var, 1.0, atol=0.07)
    np.testing.assert_allclose(rho[:, 0], f, atol=0.06)
    r = np.linspace(1e-6, 40 * ell, 200001)
    fr = 2 ** (2 / 3) / gamma(1 / 3) * (r / ell) ** (1 / 3) * kv(1 / 3, r / ell)
    np.testing.assert_allclose(np.trapezoid(fr, r), L, rtol=0.005)  # the calibration l = 1.339 L


def test_frozen_turbulence_is_divergence_free_and_the_same_vehicle_by_vehicle():
    # the same wind for a vehicle alone, in a batch, and in any chunk of it (the C loop asks by chunk)
    for modes in (32, 37):
        model = FrozenTurbulence(sigma=2.0, length=5.0, modes=modes)
        field = model.field(0.01, [np.random.default_rng(s) for s in range(7, 607)])
        alone = model.field(0.01, [np.random.default_rng(8)])
        pts = np.random.default_rng(0).normal(size=(600, 5, 3)) + [150.0, 0.0, 0.0]
        everyone = field(0.3, pts)
        np.testing.assert_array_equal(everyone[1], alone(0.3, pts[1:2])[0])
        for rows in (slice(0, 1), slice(1, 4), slice(300, 600), slice(7, 519)):
            np.testing.assert_array_equal(field(0.3, pts[rows], rows), everyone[rows])
    # div u = -sum_m (a_m . k_m) sin(...): zero because each amplitude is normal to its wave vector
    k, a, _ = model.draw(np.random.default_rng(1))
    np.testing.assert_allclose((a * k).sum(-1), 0.0, atol=1e-12)
    np.testing.assert_allclose((a**2).sum(-1), 6 * 2.0**2 / model.modes, rtol=1e-12)  # |a_m|^2 = 6 sigma^2 / M
    assert (2 * np.pi / np.linalg.norm(k, axis=1)).min() >= 0.3 * (1 - 1e-12)  # the cut at min_wavelength


def test_frozen_turbulence_kernel_is_the_mode_sum_to_rounding():
    # csrc/modes.c against the definition summed by numpy (np.cos, float64): the kernel's own cosine
    # is within 2e-14 of numpy's for phases up to 1e6 rad (its polynomial's fit error is 7e-15, the
    # reduction exact for |n| < 2^21), so a 64-mode sum of amplitude <= 0.6 m/s is within 1e-12 m/s
    theta = np.concatenate([np.linspace(-20.0, 20.0, 40001), np.random.default_rng(3).uniform(-1e6, 1e6, 40000)])
    np.testing.assert_allclose(kernel_cos(theta), np.cos(theta), rtol=0, atol=2e-14)
    model = FrozenTurbulence(sigma=1.0, length=3.0, modes=64, advection=[6.0, -2.0, 0.5])
    rngs = [np.random.default_rng([5, i]) for i in range(70)]  # 70 > the kernel's block of 64 vehicles
    field = model.field(0.01, rngs)
    k, a, phi = model.draw_all([np.random.default_rng([5, i]) for i in range(70)])
    pts = np.random.default_rng(4).normal(size=(70, 5, 3)) * 0.3 + [40.0, 0.0, -2.0]
    for t in (0.0, 7.3, 400.0):  # 400 s: phases of ~1e5 rad
        y = pts - model.advection * t
        theta = np.einsum("bpi,bmi->bpm", y, k) + phi[:, None, :]
        ref = (np.cos(theta)[..., None] * a[:, None]).sum(2)
        # beyond the cosine's 2e-14, the phases themselves round differently (another order of the
        # products): a few ulp of the largest phase, times the 64 amplitudes of <= 0.31 m/s
        ulp = np.spacing(np.abs(theta).max())
        np.testing.assert_allclose(field(t, pts), ref, rtol=0, atol=1e-12 + 4 * ulp * 64 * 0.31)
    with pytest.raises(ValueError, match=r"points of shape \(70, 9, 3\)"):
        field(0.0, np.zeros((70, 9, 3)))


# ---------------------------------------------------------------- tabulated fields


def _write_nc(path, t, z, y, x, u, v, w, names=("time", "z", "y", "x")):
    import netCDF4

    with netCDF4.Dataset(path, "w") as ds:
        axes = [(n, a) for n, a in zip(names, (t, z, y, x), strict=True) if a is not None]
        for n, a in axes:
            ds.createDimension(n, len(a))
            ds.createVariable(n, "f8", (n,))[:] = a
        dims = tuple(n for n, _ in axes)
        for name, data in (("u", u), ("v", v), ("w", w)):
            ds.createVariable(name, "f8", dims)[:] = data


def _analytic(t, z, y, x):
    """A field multilinear in (t, z, y, x): what multilinear interpolation reproduces exactly."""
    return (
        2.0 + 0.5 * x - 0.3 * y * z + 0.1 * t * x,
        -1.0 + 0.2 * y + 0.05 * x * y * z,
        0.3 * z - 0.02 * t * y,
    )


def test_a_tabulated_field_reproduces_an_analytic_field_written_to_a_file(tmp_path):
    t, z, y, x = np.linspace(0, 10, 6), np.linspace(-5, 1, 7), np.linspace(-4, 4, 9), np.linspace(-6, 6, 13)
    T, Z, Y, X = np.meshgrid(t, z, y, x, indexing="ij")
    path = tmp_path / "les.nc"
    _write_nc(path, t, z, y, x, *_analytic(T, Z, Y, X))
    field = TabulatedField(str(path))
    rng = np.random.default_rng(3)
    pts = rng.uniform([-6, -4, -5], [6, 4, 1], size=(4, 5, 3))
    for tq in (0.0, 3.7, 10.0):
        want = np.stack(_analytic(tq, pts[..., 2], pts[..., 1], pts[..., 0]), axis=-1)
        np.testing.assert_allclose(field.velocity(tq, pts), want, atol=1e-12)  # exact up to rounding
    assert list(field.data_files().values())[0] == __import__("hashlib").sha256(path.read_bytes()).hexdigest()
    outside = field.velocity(1.0, np.array([[0.0, 0.0, 0.0], [7.0, 0.0, 0.0]]))
    assert np.isfinite(outside[0]).all() and np.isnan(outside[1]).all()  # undefined beyond the grid
    clamped = TabulatedField(str(path), outside="clamp").velocity(1.0, np.array([[7.0, 0.0, 0.0]]))
    np.testing.assert_allclose(clamped[0], np.stack(_analytic(1.0, 0.0, 0.0, 6.0)), atol=1e-12)


@pytest.mark.slow
def test_the_netcdf_file_content_is_in_the_job_identity_and_the_reference_must_stay_on_its_grid(tmp_path):
    from omegaconf import OmegaConf

    from quadnn.identity import job_identity

    z, y, x = np.linspace(-3, 1, 5), np.linspace(-3, 3, 7), np.linspace(-3, 3, 7)
    Z, Y, X = np.meshgrid(z, y, x, indexing="ij")
    path = tmp_path / "field.nc"
    over = [f"wind.extra=[{{kind: netcdf, path: {path}}}]", "trajectory=hover", "sim.duration=1", "sim.transient=0"]
    ids = []
    for scale in (1.0, 1.5):
        _write_nc(path, None, z, y, x, scale * (1 + 0 * X), 0 * X, 0 * X)
        cfg = compose_config(over)
        ids.append(job_identity(OmegaConf.to_container(cfg, resolve=True), build(cfg))["job_id"])
    assert ids[0] != ids[1]  # same config, other file content: another job
    # the figure eight leaves the 3 m grid
    with pytest.raises(ConfigError, match="wind.*non-finite.*outside a tabulated field"):
        build(compose_config([*over[:1], "trajectory=figure8", "trajectory.params.size=5", "sim.duration=10"]))


def test_a_steady_height_up_file_is_read_in_the_inertial_frame(tmp_path):
    # meteorological convention: z = height (up), w positive up; quadnn's e3 points down
    z_up, y, x = np.linspace(0, 20, 11), np.linspace(-2, 2, 3), np.linspace(-2, 2, 3)
    Z, Y, X = np.meshgrid(z_up, y, x, indexing="ij")
    path = tmp_path / "steady.nc"
    _write_nc(path, None, z_up, y, x, 0.5 * Z, 0 * Z, 0.1 * Z)  # shear, and an updraft growing with height
    field = TabulatedField(str(path), z_up=True)
    w = field.velocity(0.0, np.array([[0.0, 0.0, -10.0]]))  # 10 m up
    np.testing.assert_allclose(w[0], [5.0, 0.0, -1.0], atol=1e-12)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        ("missing", "missing coordinate 'x'"),
        ("decreasing", "strictly increasing"),
        ("no_w", "missing wind variable 'w'"),
    ],
)
def test_a_bad_netcdf_file_is_a_clear_error(tmp_path, edit, message):
    import netCDF4

    path = tmp_path / "bad.nc"
    z, y, x = np.arange(3.0), np.arange(3.0), np.arange(3.0)
    with netCDF4.Dataset(path, "w") as ds:
        for n, a in (("z", z), ("y", y), ("x", x)):
            ds.createDimension(n, 3)
            if not (edit == "missing" and n == "x"):
                ds.createVariable(n, "f8", (n,))[:] = a[::-1] if (edit == "decreasing" and n == "y") else a
        for name in "uvw" if edit != "no_w" else "uv":
            ds.createVariable(name, "f8", ("z", "y", "x"))[:] = 0.0
    with pytest.raises(ValueError, match=message):
        TabulatedField(str(path))


# ---------------------------------------------------------------- flights, plug-ins, bad input


class UniformAsField(SpatialField):
    """A user's field (a plug-in): the same wind everywhere, written as a field."""

    def __init__(self, velocity):
        self.w = np.asarray(velocity, dtype=float)

    def velocity(self, t, points):
        return np.broadcast_to(self.w, points.shape).copy()


@pytest.mark.slow
def test_a_user_field_flies_and_a_uniform_one_flies_the_uniform_model_to_the_bit():
    sim = SimParams(duration=0.6, transient=0.0, log_every=1)
    base = make_run("adaptive", sim=sim, wind=Constant([4.0, -1.0, 0.5]))
    a = fly(base, 2).timeseries
    b = fly(dataclasses.replace(base, wind=UniformAsField([4.0, -1.0, 0.5])), 2).timeseries
    pd_cols = [c for c in a.columns if a[c].dtype.kind == "f"]
    np.testing.assert_array_equal(a[pd_cols].to_numpy(), b[pd_cols].to_numpy())


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ("[{kind: gust_front, speed: 0}]", "gust_front speed = 0"),
        ("[{kind: shear, profile: cubic}]", "shear profile = 'cubic'"),
        ("[{kind: frozen_turbulence, spectrum: kolmogorov}]", "frozen_turbulence spectrum"),
        ("[{kind: netcdf, path: /nonexistent.nc}]", "does not exist"),
    ],
)
def test_bad_field_parameters_fail_before_flight_naming_the_key(extra, message):
    with pytest.raises(ConfigError, match=f"wind.extra\\[0\\].*{message}"):
        build(compose_config([f"wind.extra={extra}"]))


class _Misshapen(SpatialField):
    def velocity(self, t, points):
        return np.zeros((len(points), 3))


class _Blowup(SpatialField):
    def velocity(self, t, points):
        return np.where(t > 0.5, np.nan, 0.0) * np.ones(points.shape)


@pytest.mark.parametrize(("cls", "message"), [(_Misshapen, "shape"), (_Blowup, "t = 0.5")])
def test_a_plugin_field_that_is_misshapen_or_non_finite_fails_before_flight(cls, message):
    WIND_MODELS.register("test_bad_field", replace=True)(cls)
    with pytest.raises(ConfigError, match=f"wind.*{message}"):
        build(compose_config(["wind.extra=[{kind: test_bad_field}]", "sim.duration=1", "sim.transient=0"]))


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["geometric", "geometric_integral", "adaptive", "l1"])
def test_every_controller_flies_through_the_shear_layer_and_the_gust_front(controller):
    # experiment=shear_layer (climbing through the log profile) and experiment=gust_front (the
    # figure eight met at 8 s by the front), shortened; bound: 0.15 m after the transient, ~1.7x the
    # worst measured (geometric, 0.087 m; python experiments/wind_field.py --duration 12). On the compiled
    # backend's C loop (each controller's one-vehicle artifact, built for tests/test_compiled.py), a
    # field's callback included: ~50 s a controller eager
    for scenario, duration in (("shear_layer", 8.0), ("gust_front", 11.0)):
        run = build(compose_config([f"experiment={scenario}", f"controller={controller}", f"sim.duration={duration}",
                                    "sim.transient=2", "sim.backend=compiled"]))  # fmt: skip
        s = fly(run, 1).summary.iloc[0]
        assert s["status"] == "ok", (scenario, s["reason"])
        assert s["rmse_ex"] < 0.15, (scenario, s["rmse_ex"])


@pytest.mark.slow
def test_the_field_over_the_airframe_changes_the_disturbance_moment_the_network_must_learn():
    # the same gust-front flight with every rotor in the centre's air (CentreOnly): the true Delta_2
    # (roll, pitch) differs by the hubs' differences; measured 0.0188 vs 0.0131 N m RMS over 2-12 s
    # (python experiments/wind_field.py --duration 12): the field adds > 25 %
    from quadnn.wind.field import CentreOnly

    run = build(compose_config(["experiment=gust_front", "controller=geometric", "sim.duration=11",
                                "sim.transient=2", "sim.backend=compiled"]))  # fmt: skip
    rms = []
    for wind in (run.wind, CentreOnly(run.wind)):
        ts = fly(dataclasses.replace(run, wind=wind), 1).timeseries
        after = ts[(ts["t"] >= 7.0)]  # the front reaches the path at ~7.7 s
        rms.append(np.sqrt((after[["Delta2_1", "Delta2_2"]].to_numpy() ** 2).sum(1).mean()))
    assert rms[0] > 1.25 * rms[1], rms
