"""BatchPlant: the batched entry point equals stepping each FMU instance through FMI; deactivation."""

from __future__ import annotations

import numpy as np
import pytest

from quadnn.plant import BatchPlant, PlantError

OMEGA = np.array([[880.0, 885.0, 879.0, 882.0], [870.0, 890.0, 875.0, 886.0], [881.0, 881.0, 881.0, 881.0]])
WIND = np.array([[5.0, 0.0, 0.0], [0.0, -3.0, 1.0], [2.0, 2.0, 0.0]])


def _run(bp: BatchPlant, steps: int = 50) -> np.ndarray:
    bp.reset(x0=[[0, 0, -1], [1, 0, -1], [0, 1, -1]])
    for _ in range(steps):
        bp.step(OMEGA, WIND, 0.002)
    return bp.out.copy()


@pytest.mark.parametrize("threads", [1, 2])
def test_batched_extension_equals_plain_fmi_calls(fmu_path, threads):
    with BatchPlant(3, fmu_path, threads=threads) as bp:
        assert bp._fn is not None  # the FMU exports qw_batch_step
        fast = _run(bp)
        bp._fn = None  # what an FMU without the extension gets: one FMI call per instance
        plain = _run(bp)
    np.testing.assert_array_equal(fast, plain)
    assert not np.allclose(fast[0], fast[1])  # three different vehicles


def test_stepping_without_diagnostics_gives_the_same_states(fmu_path):
    with BatchPlant(3, fmu_path) as bp:
        full = _run(bp)
        bp.diagnostics = False  # states only: the FMU skips its diagnostics evaluation
        fast = _run(bp)
        stale = bp.out[:, 18:].copy()
        bp.step(OMEGA, WIND, 0.002)
        np.testing.assert_array_equal(bp.out[:, 18:], stale)  # the diagnostic columns were not refreshed
    np.testing.assert_array_equal(fast[:, :18], full[:, :18])  # the states are the same to the bit


def test_deactivated_vehicles_keep_their_last_outputs_and_failures_name_the_vehicle(fmu_path):
    with BatchPlant(3, fmu_path) as bp:
        _run(bp, 10)
        frozen, moving = bp.out[1].copy(), bp.out[0].copy()
        bp.set_active(np.array([True, False, True]))
        for _ in range(10):
            bp.step(OMEGA, WIND, 0.002)
        np.testing.assert_array_equal(bp.out[1], frozen)  # not stepped
        assert not np.array_equal(bp.out[0], moving)  # the others are
        bad = OMEGA.copy()
        bad[2, 0] = np.nan
        with pytest.raises(PlantError, match=r"vehicles \[2\].*omega_1 = nan is not finite") as exc:
            bp.step(bad, WIND, 0.002)
        assert exc.value.vehicles == [2]
