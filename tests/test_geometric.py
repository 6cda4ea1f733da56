"""Geometric controller and allocation: closed forms, and Omega_c / dOmega_c against finite differences of R_c."""

from __future__ import annotations

import math

import torch

from quadnn.allocation import Allocator, allocation_matrix, rotor_positions
from quadnn.controllers.geometric import GeometricController, geometric_control
from quadnn.params import GeometricGains, Vehicle
from quadnn.so3 import hat, rotvec_to_rotmat, vee
from quadnn.trajectory import figure8, hover

VEH = Vehicle()
J = torch.tensor(VEH.J, dtype=torch.float64)  # principal moments, (3,)
J_MAT = torch.diag(J)
G = GeometricGains()
Z3 = torch.zeros(3, dtype=torch.float64)
E3 = torch.tensor([0.0, 0.0, 1.0], dtype=torch.float64)


P = GeometricController(VEH.m, VEH.J, VEH.g, G).geometric_parameters(0.002)  # the law's parameters, by name


def _ctrl(x, v, R, W, xd, b1d, D1=Z3, D2=Z3):
    return geometric_control(x, v, R, W, xd, b1d, P, D1, D2)


def test_hover_equilibrium_gives_weight_and_zero_moment():
    xd, b1d = hover((1.0, 2.0, -3.0))(0.0)
    u = _ctrl(xd[0], Z3, torch.eye(3, dtype=torch.float64), Z3, xd, b1d)
    assert math.isclose(u.f.item(), VEH.m * VEH.g, rel_tol=1e-15)  # f = m g (docs/model.md section 1 pin)
    torch.testing.assert_close(u.M, Z3, rtol=0, atol=1e-15)
    torch.testing.assert_close(u.Rc, torch.eye(3, dtype=torch.float64), rtol=0, atol=1e-15)


def test_attitude_error_closed_form_for_a_yaw_offset():
    # R = Rz(th), Rc = I: e_R = (Rc^T R - R^T Rc)^vee / 2 = [0, 0, sin th], Psi = 1 - cos th
    th = 0.3
    xd, b1d = hover()(0.0)
    R = rotvec_to_rotmat(th * E3)
    u = _ctrl(Z3, Z3, R, Z3, xd, b1d)
    torch.testing.assert_close(u.eR, torch.tensor([0, 0, math.sin(th)], dtype=torch.float64), rtol=0, atol=1e-15)
    assert math.isclose(u.Psi.item(), 1 - math.cos(th), rel_tol=1e-14)
    # M = -kR e_R for Omega = 0 and a constant Rc (Omega_c = dOmega_c = 0)
    torch.testing.assert_close(u.M, -G.kR * u.eR, rtol=0, atol=1e-14)


def _simplified_rhs(y, t, traj, D1):
    """Closed loop on the controller's own model (eqs. E1, E2 with Delta = Delta1_bar, 0)."""
    x, v, R, W = y[:3], y[3:6], y[6:15].reshape(3, 3), y[15:]
    xd, b1d = traj(t)
    u = _ctrl(x, v, R, W, xd, b1d, D1)
    dv = VEH.g * E3 - (u.f * R[:, 2] + D1) / VEH.m
    dW = torch.linalg.solve(J_MAT, u.M - torch.linalg.cross(W, J_MAT @ W, dim=-1))
    return torch.cat([v, dv, (R @ hat(W)).flatten(), dW]), u


def test_omega_c_and_its_derivative_match_finite_differences_of_Rc():
    traj = figure8(size=2.0, period=6.0)
    D1 = torch.tensor([1.5, -0.8, 0.4], dtype=torch.float64)  # exercises the Delta1_bar path of dA
    xd0, _ = traj(0.0)
    y = torch.cat(
        [
            xd0[0] + torch.tensor([0.3, -0.2, 0.1], dtype=torch.float64),
            Z3,
            rotvec_to_rotmat(torch.tensor([0.1, -0.2, 0.3], dtype=torch.float64)).flatten(),
            torch.tensor([0.2, 0.1, -0.3], dtype=torch.float64),
        ]
    )
    h = 1e-4
    rows = []
    for k in range(3):  # RK4 on the model: the states at t - h, t, t + h
        f1, u = _simplified_rhs(y, k * h, traj, D1)
        rows.append(u)
        f2, _ = _simplified_rhs(y + h / 2 * f1, k * h + h / 2, traj, D1)
        f3, _ = _simplified_rhs(y + h / 2 * f2, k * h + h / 2, traj, D1)
        f4, _ = _simplified_rhs(y + h * f3, k * h + h, traj, D1)
        y = y + h / 6 * (f1 + 2 * f2 + 2 * f3 + f4)
    prev, mid, nxt = rows
    dRc = (nxt.Rc - prev.Rc) / (2 * h)
    Omega_fd = vee(mid.Rc.T @ dRc)
    dOmega_fd = (nxt.Omega_c - prev.Omega_c) / (2 * h)
    assert mid.Omega_c.norm() > 0.1 and mid.dOmega_c.norm() > 0.1  # not a trivial agreement
    # central differences: error ~ h^2 |d^3 Rc| ~ 1e-8 plus the RK4 step error
    torch.testing.assert_close(mid.Omega_c, Omega_fd, rtol=0, atol=1e-6)
    torch.testing.assert_close(mid.dOmega_c, dOmega_fd, rtol=0, atol=1e-5)


def test_allocation_matrix_from_geometry_matches_design_rows():
    dh, ctq = 0.315, 0.0105
    B = allocation_matrix(rotor_positions(dh, -0.007), ctq)
    expected = torch.tensor(
        [[1, 1, 1, 1], [0, dh, 0, -dh], [dh, 0, -dh, 0], [-ctq, ctq, -ctq, ctq]], dtype=torch.float64
    )  # docs/model.md section 3
    torch.testing.assert_close(B, expected, rtol=0, atol=1e-17)


def test_allocation_round_trip_and_saturation_flag():
    a = Allocator(rotor_positions(0.315, -0.007), 1.37e-5, 0.0105, 0.0, 1400.0, mode="clip")
    f = torch.tensor([42.0, 42.0, 200.0], dtype=torch.float64)
    M = torch.tensor([[0.1, -0.2, 0.05], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]], dtype=torch.float64)
    omega, sat, _, authority = a(f, M)
    T = 1.37e-5 * omega**2
    torch.testing.assert_close(T[:2] @ a.B.T, torch.cat([f[:2, None], M[:2]], -1), rtol=1e-12, atol=1e-12)
    assert sat.tolist() == [False, False, True]  # 200 N needs 1910 rad/s per rotor > 1400
    assert torch.all(omega[2] == 1400.0)
    # authority: 1 minus the largest rotor shortfall over the largest thrust, 1 - (50 - T_max)/T_max
    T_max = 1.37e-5 * 1400.0**2
    torch.testing.assert_close(authority, torch.tensor([1.0, 1.0, 1 - (50.0 - T_max) / T_max], dtype=torch.float64))
    # continuous across the limit (it drives the adaptation's anti-windup): 4 T_max (1 +- 1e-9)
    _, sat2, _, auth2 = a(torch.tensor([4 * T_max * (1 - 1e-9), 4 * T_max * (1 + 1e-9)], dtype=torch.float64),
                          torch.zeros(2, 3, dtype=torch.float64))  # fmt: skip
    assert sat2.tolist() == [False, True] and float((auth2 - 1).abs().max()) < 1e-8


def test_commanded_rates_are_limited_where_the_demanded_force_passes_near_zero():
    # an updraft: the vehicle rising at 2 m/s makes A ~ 0 (b3c = -A/|A| turns arbitrarily fast);
    # Omega_c and dOmega_c are scaled to norms 6 rad/s and 100 rad/s^2 (quadnn/controllers/geometric.py)
    from quadnn.controllers.geometric import DOMEGA_C_MAX, OMEGA_C_MAX, limit_norm

    w = torch.tensor([[3.0, 4.0, 0.0], [0.3, 0.4, 0.0]], dtype=torch.float64)
    want = torch.tensor([[0.6, 0.8, 0.0], [0.3, 0.4, 0.0]], dtype=torch.float64)
    torch.testing.assert_close(limit_norm(w, 1.0), want)
    xd = torch.zeros(5, 3, dtype=torch.float64)
    xd[0, 2] = -2.0
    b1d = torch.zeros(3, 3, dtype=torch.float64)
    b1d[0, 0] = 1.0
    R = torch.eye(3, dtype=torch.float64)
    v = torch.tensor([0.01, 0.0, -1.7], dtype=torch.float64)  # k_v e_v cancels most of m g: |A| = 1.3 N
    x = torch.tensor([0.0, 0.0, -2.0], dtype=torch.float64)
    out = _ctrl(x, v, R, Z3, xd, b1d)
    assert float(torch.linalg.vector_norm(out.Omega_c)) <= OMEGA_C_MAX * (1 + 1e-12)
    assert float(torch.linalg.vector_norm(out.dOmega_c)) <= DOMEGA_C_MAX * (1 + 1e-12)
    assert float(torch.linalg.vector_norm(out.dOmega_c)) > 0.999 * DOMEGA_C_MAX  # the limit acts here
