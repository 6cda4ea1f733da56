"""Co-Simulation stepping: SO(3) preserved, exact landing on the requested time."""

from __future__ import annotations

import numpy as np

from quadnn.plant import Plant

JD = np.array([0.0820, 0.0845, 0.1377])  # docs/model.md section 5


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


def test_cf4_is_fourth_order_on_a_tumbling_vehicle_in_wind(plant):
    # the full model (aero on): unequal rotor speeds, 6 m/s of side wind, spinning start, so every
    # force and moment depends on the state. Halving the internal step must divide the error at
    # t = 0.5 s by 2^4 = 16 (reference: a step 8x smaller; its own error is 4096x below e(h)).
    def final(dt_internal: float) -> np.ndarray:
        plant.reset(params={"dt_internal": dt_internal}, v0=[1.0, 0.0, -0.5], Omega0=[1.5, -1.0, 2.0])
        w = plant.get(["omega_hover"])[0]
        plant.step([1.02 * w, 0.97 * w, 1.01 * w, 0.99 * w], [0.0, 6.0, 0.0], 0.5)
        return plant.out[:18].copy()

    h = 0.02
    ref = final(h / 8)
    e1, e2 = (np.linalg.norm(final(s) - ref) for s in (h, h / 2))
    assert e1 > 1e-9  # far above round-off, so the ratio measures the method
    assert 14.0 <= e1 / e2 <= 18.0, e1 / e2


def test_a_stopped_rotor_has_no_hub_moment_and_no_flapping(plant):
    # rotors stopped in 8 m/s of wind, not rotating: no thrust, torque, flapping or hub-spring
    # moment, and body drag acts at the centre of mass, so the total moment is exactly zero
    out = plant.evaluate([0.0] * 4, [8.0, 0.0, 0.0])
    idx = plant.index
    assert all(out[idx[f"alpha_{j}"]] == 0.0 for j in (1, 2, 3, 4))
    assert all(out[idx[f"M_{i}"]] == 0.0 for i in (1, 2, 3))
    assert out[idx["F_1"]] > 0  # the wind still pushes (body drag): the state is windy
    # one rotor stopped among spinning ones: only that rotor's flapping is zero
    w = plant.get(["omega_hover"])[0]
    out = plant.evaluate([w, 0.0, w, w], [8.0, 0.0, 0.0])
    assert out[idx["alpha_2"]] == 0.0 and out[idx["alpha_1"]] > 0.0
