"""Physics through fmpy, each against an independent number (closed forms or tests/reference_model)."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest

import reference_model as ref
from quadnn.plant import Plant

P = ref.Params()


def _hover_closed_form():
    # docs/model.md section 2: C_T = (s a/2)(theta0/3 - lambda/2), lambda = sqrt(C_T/2); i.e. the
    # positive root of 2 lam^2 + (k/2) lam - k theta0/3 = 0 with k = s a / 2.
    k = P.s * P.Cla / 2
    lam = np.roots([2.0, k / 2, -k * P.theta0 / 3]).max()
    return 2 * lam**2, lam


def _out(plant: Plant, names):
    return np.array([plant.out[plant.index[n]] for n in names])


def test_hover_coefficients_equal_the_closed_form(plant):
    ct, lam = _hover_closed_form()
    ct_prime = ct * P.rho * np.pi * P.rp**4
    w_h = np.sqrt(P.m * P.g / (4 * ct_prime))
    np.testing.assert_allclose(plant.get(["C_T_prime", "omega_hover"]), [ct_prime, w_h], rtol=1e-13)
    np.testing.assert_allclose(plant.get(["C_TQ"])[0], P.rp * (ct * lam + P.CD0 * P.s / 8) / ct, rtol=1e-13)
    assert 870 < w_h < 890  # docs/model.md section 5: "about 882 rad/s per rotor"
    plant.evaluate([w_h] * 4, [0, 0, 0])
    np.testing.assert_allclose(_out(plant, [f"C_T_{j}" for j in (1, 2, 3, 4)]), ct, rtol=1e-12)
    np.testing.assert_allclose(_out(plant, [f"lambda_{j}" for j in (1, 2, 3, 4)]), lam, rtol=1e-12)
    np.testing.assert_allclose(_out(plant, [f"alpha_{j}" for j in (1, 2, 3, 4)]), 0.0, atol=1e-15)
    # thrust balances weight: U_e = 0, M_e = 0 (docs/model.md section 1 convention pin)
    np.testing.assert_allclose(_out(plant, ["F_1", "F_2", "F_3", "M_1", "M_2", "M_3"]), 0.0, atol=1e-12)


def test_hover_holds_position_within_1mm_for_10s(plant):
    w_h = plant.get(["omega_hover"])[0]
    for _ in range(5000):
        plant.step([w_h] * 4, [0, 0, 0], 0.002)
    assert np.linalg.norm(plant.state()["x"]) < 1e-3


def test_full_model_matches_reference_forces_at_a_windy_state(plant):
    rng = np.random.default_rng(0)
    R0 = ref_rot(rng)
    v0, W0, vw, om = [1.0, -2.0, 0.5], [0.3, -0.2, 0.4], np.array([6.0, 3.0, -1.0]), [850, 905, 870, 890]
    plant.reset(R0=R0, v0=v0, Omega0=W0)
    plant.evaluate(om, vw)  # outputs are evaluated at the (unchanged) state with these inputs
    U, M, rows = ref.forces(P, np.zeros(3), np.array(v0), R0, np.array(W0), om, vw)
    Up, Mp = ref.simplified(P, R0, om)
    np.testing.assert_allclose(_out(plant, ["F_1", "F_2", "F_3"]), U, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(_out(plant, ["M_1", "M_2", "M_3"]), M, rtol=1e-9, atol=1e-10)
    np.testing.assert_allclose(_out(plant, ["Delta1_1", "Delta1_2", "Delta1_3"]), Up - U, atol=1e-9)
    np.testing.assert_allclose(_out(plant, ["Delta2_1", "Delta2_2", "Delta2_3"]), Mp - M, atol=1e-10)
    for q in ("T", "Q", "C_T", "lambda", "alpha"):
        np.testing.assert_allclose(
            _out(plant, [f"{q}_{j}" for j in (1, 2, 3, 4)]), [r[q] for r in rows], rtol=1e-9, err_msg=q
        )


def ref_rot(rng) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_rotvec(rng.normal(size=3) * 0.3).as_matrix()


def test_drag_opposes_the_air_relative_velocity(plant):
    # flapping off so that the rotor force is exactly -sum(T) R e3; the rest of U_e is D + m g e3
    v0, vw = np.array([3.0, 1.0, -2.0]), np.array([1.0, -2.0, 0.0])
    plant.reset(params={"C_alpha": 0.0}, v0=v0)
    w_h = plant.get(["omega_hover"])[0]
    plant.evaluate([w_h] * 4, vw)
    T = _out(plant, ["T_1", "T_2", "T_3", "T_4"]).sum()
    D = _out(plant, ["F_1", "F_2", "F_3"]) - (P.m * P.g - T) * ref.E3
    rel = v0 - vw
    np.testing.assert_allclose(D, -P.C_d * np.linalg.norm(rel) * rel, rtol=1e-10)  # eq. Drag
    assert D @ rel < 0


def test_flapping_tilts_thrust_downwind_and_damps_motion(plant):
    w_h = plant.get(["omega_hover"])[0]
    plant.reset(params={"C_d": 0.0})
    plant.evaluate([w_h] * 4, [5.0, 0.0, 0.0])  # wind from -x to +x, vehicle at rest
    F_wind = _out(plant, ["F_1", "F_2"])
    alpha = _out(plant, ["alpha_1"])[0]
    T = _out(plant, ["T_1", "T_2", "T_3", "T_4"])
    assert F_wind[0] > 0 and abs(F_wind[1]) < 1e-12  # downwind
    np.testing.assert_allclose(F_wind[0], T.sum() * np.sin(alpha), rtol=1e-12)  # eq. d_T, |u_h| = 5
    np.testing.assert_allclose(alpha, P.C_alpha * 5.0, rtol=1e-14)  # eq. alpha
    M2_wind = _out(plant, ["M_2"])[0]
    plant.reset(params={"C_d": 0.0}, v0=[5.0, 0.0, 0.0])
    plant.evaluate([w_h] * 4, [0.0, 0.0, 0.0])  # moving +x through still air
    F_move = _out(plant, ["F_1", "F_2"])
    assert F_move[0] < 0  # opposes the motion: damping
    np.testing.assert_allclose(F_move, -F_wind, atol=1e-12)  # only air-relative velocity matters
    # hub-spring moment has the sense of r_j x T_j d_j for rotors above the CoM (d_v < 0):
    # tilting toward +b1 pitches about -b2
    assert M2_wind < 0


def test_yaw_torque_signs_match_the_allocation_matrix(plant):
    # simplified model: M = allocation matrix built from the rotor geometry times T'
    plant.reset(params={"aero": False})
    w = np.array([880.0, 900.0, 870.0, 910.0])
    plant.evaluate(w, [0, 0, 0])
    T = P.CT_prime * w**2
    dh, ctq = P.dh, P.C_TQ
    B = np.array([[1, 1, 1, 1], [0, dh, 0, -dh], [dh, 0, -dh, 0], [-ctq, ctq, -ctq, ctq]])  # docs/model.md section 3
    fM = B @ T
    np.testing.assert_allclose(_out(plant, ["M_1", "M_2", "M_3"]), fM[1:], rtol=1e-12)
    np.testing.assert_allclose(-_out(plant, ["F_3"])[0] + P.m * P.g, fM[0], rtol=1e-12)
    # the full model in still air at rest has the same yaw signs: rotors 2, 4 faster -> +M_3
    plant.reset()
    plant.evaluate([880.0, 900.0, 880.0, 900.0], [0, 0, 0])
    Q = _out(plant, ["Q_1", "Q_2", "Q_3", "Q_4"])
    M3 = _out(plant, ["M_3"])[0]
    assert M3 > 0
    np.testing.assert_allclose(M3, -Q[0] + Q[1] - Q[2] + Q[3], rtol=1e-12)


# ------------------------------------------------------------------ inflow solve
def _inflow_fn(fmu_binary):
    lib = ctypes.CDLL(str(fmu_binary))
    f = lib.qw_inflow
    d = ctypes.c_double
    f.argtypes = [d, d, d, d, d, ctypes.POINTER(d), ctypes.POINTER(d), ctypes.POINTER(d)]
    f.restype = ctypes.c_int
    return f


@pytest.mark.parametrize("V", [145.0, 10.0, 1.0, 1e-3, 1e-6])  # tip speed, m/s; -> 0 is omega -> 0
def test_inflow_solve_converges_on_a_grid_including_vortex_ring(fmu_binary, V):
    f = _inflow_fn(fmu_binary)
    k = P.s * P.Cla / 2
    L, tau, res = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
    lam_h = _hover_closed_form()[1]
    mu_x = [0.0, 1e-3, 0.01, 0.05, 0.1, 0.3, 1.0]
    # mu_z from fast descent through the vortex ring (lambda + mu_z = 0 at -lam_h) to climb
    mu_z = [-2.0, -1.0, -0.3, -0.1, -2 * lam_h, -lam_h, -0.5 * lam_h, -1e-3, 0.0, 0.05, 0.3, 1.0]
    for mx in mu_x:
        for mz in mu_z:
            it = f(k, P.theta0, V, mx * V, mz * V, ctypes.byref(L), ctypes.byref(tau), ctypes.byref(res))
            assert it >= 0, (mx, mz)
            assert np.isfinite([L.value, tau.value, res.value]).all()
            assert res.value < 1e-12, (mx, mz, res.value)
            lam, ct = L.value / V, tau.value / V**2
            # independent check in the paper's nondimensional form: lambda = C_T / (2 sqrt(...))
            np.testing.assert_allclose(2 * lam * np.hypot(mx, lam + mz), ct, atol=1e-11 * (1 + mx**2 + mz**2))


def test_inflow_solve_against_brentq(fmu_binary):
    f = _inflow_fn(fmu_binary)
    k = P.s * P.Cla / 2
    L, tau, res = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
    for mx, mz in [(0.0, 0.0), (0.05, 0.0), (0.03, 0.02), (0.08, -0.01), (0.2, 0.1)]:
        f(k, P.theta0, 145.0, mx * 145.0, mz * 145.0, ctypes.byref(L), ctypes.byref(tau), ctypes.byref(res))
        ct, lam = ref.inflow(P, mx, mz)
        np.testing.assert_allclose([L.value / 145.0, tau.value / 145.0**2], [lam, ct], rtol=1e-12)


def test_stopped_rotor_and_extreme_inputs_give_finite_outputs(plant):
    plant.reset(v0=[0.0, 0.0, 3.0])  # descending at 3 m/s
    for omega in ([0.0, 880.0, 880.0, 880.0], [1e-9, 1e-3, 1.0, 3000.0]):
        plant.step(omega, [12.0, -7.0, 4.0], 1e-3)
        assert np.isfinite(plant.out).all()
        assert plant.out[plant.index["inflow_residual"]] < 1e-12
    plant.reset()
    plant.evaluate([0.0, 880.0, 880.0, 880.0], [5.0, 0.0, 0.0])
    assert plant.out[plant.index["T_1"]] == 0.0 and plant.out[plant.index["Q_1"]] == 0.0


def test_a_nearly_stopped_rotor_in_wind_gives_small_continuous_forces(plant):
    # below a tip speed of 1 m/s (fmu/src/quadrotor.c, V_TIP_LOW) thrust, torque and hub moment
    # fade to zero with (V / 1 m/s)^2: without it the momentum-theory torque P/omega grew like
    # 1/omega (1e6 N m at 1e-6 rad/s in 17 m/s of wind) and blew up the attitude
    idx = plant.index
    r_p = 0.165
    prev = None
    for w in (1e-6, 1e-4, 1e-2, 1.0, 1.0 / r_p * (1 - 1e-9), 1.0 / r_p * (1 + 1e-9), 10.0):
        o = plant.evaluate([881.0, w, 881.0, 881.0], [12.0, 11.0, -3.0])
        T, Q = o[idx["T_2"]], o[idx["Q_2"]]
        assert np.isfinite([T, Q]).all() and abs(Q) < 0.2 and 0 <= T < 1.0, (w, T, Q)
        if prev is not None and w == 1.0 / r_p * (1 + 1e-9):  # continuous across V = 1 m/s
            assert abs(T - prev[0]) < 1e-6 and abs(Q - prev[1]) < 1e-6
        prev = (T, Q)
    o = plant.evaluate([881.0, 1e-6, 881.0, 881.0], [12.0, 11.0, -3.0])
    assert abs(o[idx["Q_2"]]) < 1e-6 and o[idx["T_2"]] < 1e-9  # -> 0 with omega
