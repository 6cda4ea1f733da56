"""Co-Simulation stepping: SO(3) preserved, exact landing on the requested time."""

from __future__ import annotations

import numpy as np

from quadnn.plant import Plant

JD = np.array([0.0820, 0.0845, 0.1377])  # DESIGN.md section 5


def _tumble(plant: Plant, seconds: float, h: float, dt_internal: float):
    # rotors off and the simplified model: the only moment is zero, so this is torque-free
    plant.reset(params={"aero": False, "dt_internal": dt_internal}, Omega0=[3.0, -2.0, 5.0])
    for _ in range(int(round(seconds / h))):
        plant.step([0.0] * 4, [0.0] * 3, h)
    s = plant.state()
    return s["R"], s["Omega"]


def test_rotation_stays_orthonormal_over_100s_of_tumbling(plant):
    R, _ = _tumble(plant, 100.0, 1e-3, 1e-3)
    assert np.linalg.norm(R.T @ R - np.eye(3)) < 1e-12
    assert abs(np.linalg.det(R) - 1.0) < 1e-12


def test_torque_free_tumbling_conserves_energy_and_momentum(plant):
    W0 = np.array([3.0, -2.0, 5.0])
    R, W = _tumble(plant, 10.0, 1e-3, 2.5e-4)
    ke0, ke = 0.5 * W0 @ (JD * W0), 0.5 * W @ (JD * W)
    h0, h = JD * W0, R @ (JD * W)  # inertial angular momentum R J Omega, R(0) = I
    assert abs(ke - ke0) / ke0 < 1e-9
    assert np.linalg.norm(h - h0) / np.linalg.norm(h0) < 1e-9


def test_step_not_a_multiple_of_the_internal_step_lands_exactly(plant):
    # free fall in the simplified model with rotors off: x3 = g t^2 / 2, which RK4 integrates
    # exactly, so any error in the landing time shows as an error in x3.
    plant.reset(params={"aero": False, "dt_internal": 1e-3})
    t = 0.0
    for h in (0.0025, 0.0007, 0.0133):
        plant.step([0.0] * 4, [0.0] * 3, h)
        t += h
        assert plant.out[2] == np.float64(plant.out[2])
        np.testing.assert_allclose(plant.out[2], 0.5 * 9.81 * t**2, rtol=1e-13)
    status = plant._fmu.getRealStatus(2)  # fmi2LastSuccessfulTime
    assert abs(status - t) < 1e-15
