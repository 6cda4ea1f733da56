"""The FMU's lane kernel (fmu/src/lanes.c): eight vehicles per call, structure of arrays, equal to
the per-instance FMI step.

The reference is ``Plant.step`` (one ``fmi2DoStep`` per vehicle, qw_step of quadrotor.c). Both are
the model of fmu/src/model.h, on one lane and on eight; the issue asks for agreement to 1e-12
relative; each lane performs the one-lane operations in their order with no contraction, so here
it agrees to the bit (0), and the tolerance is the issue's. What this guards: a lane-width
dependence (a select whose lanes interact, the masked Newton solve, libm on far lanes).
"""

from __future__ import annotations

import numpy as np
import pytest
import torch

from quadnn.plant import STATE_NAMES, BatchPlant, Plant
from quadnn.so3 import rotvec_to_rotmat

B = 11  # one full group of eight and a partial group of three (padded lanes)
NS = len(STATE_NAMES)


def _fly(
    params: list[dict],
    fmu_path,
    steps: int = 40,
    h: float = 0.002,
    far: bool = False,
    field: bool = False,
    outputs: bool = False,
) -> float:
    """Largest relative state difference, BatchPlant (lanes) vs one Plant per vehicle, over ``steps``
    steps of random rotor speeds and wind from random tumbling states. ``far``: vehicle 5 spins at
    ~970 rad/s (rotation angles |h W / 2| ~ 0.97 rad per step) and vehicle 6 flies at 250 m/s into
    200 m/s of wind (the FMU's bound; flapping angles C_alpha u_h ~ 0.9 rad): sin and cos beyond
    the polynomial's pi/4, from libm. ``field``: random hub-wind offsets on every vehicle but 3 and 9
    (a group mixing lanes in a field and lanes in uniform wind). ``outputs``: every output compared, the
    derivatives and diagnostics too (the lane kernel's model evaluation after the step)."""
    rng = np.random.default_rng(7)
    x0, v0, W0 = rng.normal(size=(B, 3)), 3 * rng.normal(size=(B, 3)), 2 * rng.normal(size=(B, 3))
    if far:
        W0[5] = [900.0, -300.0, 200.0]
        v0[6] = [-250.0, 0.0, 0.0]
    R0 = rotvec_to_rotmat(torch.from_numpy(rng.normal(size=(B, 3)) * 2.0)).numpy()  # up to ~2 pi
    ref = [Plant(fmu_path) for _ in range(B)]
    worst = 0.0
    with BatchPlant(B, fmu_path) as bp:
        assert bp.lanes
        bp.diagnostics = outputs
        for i, (p, pb) in enumerate(zip(ref, bp.plants, strict=True)):
            p.reset(params[i], x0[i], v0[i], R0[i], W0[i])
            pb.reset(params[i], x0[i], v0[i], R0[i], W0[i])
        bp.set_active(np.ones(B, dtype=bool))
        w = ref[0].get(["omega_hover"])[0]
        for _ in range(steps):
            om = (w * (1 + 0.3 * rng.normal(size=(B, 4)))).clip(0.0)
            om[0, 1] = 0.0  # a stopped rotor (no inflow solve, no flapping)
            om[1, 2] = 3.0  # below V_TIP_LOW: the fading thrust and torque
            vw = 6 * rng.normal(size=(B, 3))
            vw[2] = 0.0  # still air
            if far:
                vw[6] = [200.0, 0.0, 20.0]
            dvw = 1.5 * rng.normal(size=(B, 12)) if field else None
            if field:
                dvw[[3, 9]] = 0.0
            out = bp.step(om, vw, h, dvw)
            for i, p in enumerate(ref):
                o = p.step(om[i], vw[i], h, None if dvw is None else dvw[i])
                n = len(o) if outputs else NS
                assert out.shape[1] == len(o)
                a, b = out[i, :n], o[:n]
                assert np.array_equal(np.isnan(a), np.isnan(b))  # (a stopped rotor's diagnostics may be NaN)
                a, b = np.nan_to_num(a), np.nan_to_num(b)
                worst = max(worst, float((np.abs(a - b) / np.maximum(1.0, np.abs(b))).max()))
    for p in ref:
        p.close()
    return worst


def test_lanes_equal_the_per_instance_step(fmu_path):
    assert _fly([{}] * B, fmu_path) <= 1e-12


def test_the_derivatives_and_diagnostics_a_batch_step_reads_are_the_per_instance_ones(fmu_path):
    # a read of der(v), der(Omega), T, Delta1 ... after a batch step is evaluated on the lanes
    # (qw_derivatives_lanes: a sensed flight reads the accelerations every period; before 2026-12-24
    # each instance's read ran the model once more in scalar code), to the bit, in a wind field and
    # beyond the sine polynomial, the padded lanes of the partial group included
    assert _fly([{}] * B, fmu_path, outputs=True) == 0.0
    assert _fly([{}] * B, fmu_path, steps=8, far=True, field=True, outputs=True) == 0.0


def test_lanes_in_a_wind_field_equal_the_per_instance_step(fmu_path):
    # each rotor in its own air (dvw, docs/model.md section 11), lanes with and without it in one group
    assert _fly([{}] * B, fmu_path, field=True) == 0.0


def test_lanes_with_mixed_parameters_and_substeps(fmu_path):
    # groups break where the parameters change (mass, the simplified model) and two internal steps
    heavy, simple = {"m": 5.6, "dt_internal": 0.001}, {"aero": False}
    params = [{}] * 3 + [heavy] * 5 + [simple] * 2 + [{}]
    assert _fly(params, fmu_path) <= 1e-12


def test_lanes_with_motor_lag_slew_limits_and_faults(fmu_path):
    # eq. motor on every lane (random commands +-30 % of hover: the lag and the slew limit bind, up
    # and down) and a weak rotor; the lanes call the scalar motor model, so equality is to the bit
    lag = {"tau_up": 0.03, "tau_down": 0.05, "omega_dot_max": 2e4, "eta_2": 0.6}
    params = [lag] * 8 + [{}] * 2 + [{"tau_up": 0.01, "omega_min": 200.0}]
    assert _fly(params, fmu_path) == 0.0


def test_lanes_beyond_the_sine_polynomial(fmu_path):
    # the lanes whose sin/cos arguments pass pi/4 take libm's values, as qw_step does. Asserted to
    # the bit: the polynomial is still within an ulp or so at ~1 rad, so only equality tells a lane
    # that kept the polynomial's value from one that took libm's
    assert _fly([{}] * B, fmu_path, steps=10, far=True) == 0.0


@pytest.mark.slow
def test_the_sine_polynomial_is_within_an_ulp_of_libm(tmp_path):
    """qw_sincos_poly (fmu/src/quadrotor.h) against glibc's sin and cos on 10^6 points of [-pi/4, pi/4].

    Reference: libm (correctly rounded in practice, < 1 ulp documented). 1 ulp: Horner's rounding in
    double is below half an ulp for these alternating series (|z| <= 0.62, terms falling by ~10x),
    the truncation below 1e-19, so the result is libm's value or a neighbour of it (measured 1.000
    on this box). Arguments beyond pi/4 (and NaN) go to libm unchanged ("beyond 1").
    """
    import subprocess
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "fmu"))
    import build

    # the driver with quadrotor.c only, the FMU's flags (build_driver also links lanes.c, 16 s of
    # target clones this driver never calls: 1.3 s instead of ~17 s)
    exe = tmp_path / "sincos_ulp"
    build._compile(exe, [], [build.HERE / "tests" / "sincos_ulp.c", build.HERE / "src" / "quadrotor.c"], shared=False)
    out = subprocess.run([str(exe), "1000000"], capture_output=True, text=True, check=True, timeout=60).stdout
    _, s, _, c, _, beyond = out.split()
    assert float(s) <= 1.0 and float(c) <= 1.0, out
    assert beyond == "1", out


def test_the_kernel_reports_its_instruction_set(fmu_path):
    with BatchPlant(1, fmu_path) as bp:
        assert bp.isa in ("avx512f", "avx2", "baseline")
        bp.lanes = False  # per-instance fmi2DoStep, the reference
        assert not bp.lanes
        bp.lanes = True


@pytest.mark.parametrize("lanes", [True, False])
def test_a_lost_vehicle_fails_alone(fmu_path, lanes):
    """A non-finite state in one lane stops that vehicle with its FMI error; its neighbours fly on."""
    from quadnn.plant import PlantError

    with BatchPlant(9, fmu_path) as bp:
        bp.lanes = lanes
        bp.diagnostics = False
        w = bp.plants[0].get(["omega_hover"])[0]
        om, vw = np.full((9, 4), w), np.zeros((9, 3))
        bp.plants[4].reset(Omega0=[1e100, 0.0, 0.0])  # finite now, overflows within the step
        bp.set_active(np.ones(9, dtype=bool))
        with pytest.raises(PlantError) as err:
            bp.step(om, vw, 0.002)
        bp.lanes = True
    assert err.value.vehicles == [4]
    assert "not finite" in str(err.value)
