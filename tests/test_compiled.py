"""The compiled backend (torch.export + AOTInductor) against the eager reference it is traced from.

Expected numbers come from the eager functions themselves; the tolerance 1e-11 covers Inductor's
reassociation of floating-point sums (measured differences ~1e-13 on these magnitudes), far
below anything physical. The first run of this file compiles two artifacts (~1 min each) into
build/aot; later runs load them.
"""

from __future__ import annotations

import dataclasses

import pytest
import torch

from quadnn import aot
from quadnn.allocation import Allocator, rotor_positions
from quadnn.config import GustConf, WindConf
from quadnn.controllers import make_controller
from quadnn.params import ConfigError, ControllerParams, GeometricGains, NetworkParams, NetworksParams, Vehicle
from quadnn.period import BLOCK_COLUMNS, ControlStep
from quadnn.simulation import SimParams, fly
from quadnn.so3 import rotvec_to_rotmat
from quadnn.trajectory import figure8

VEH = Vehicle()
TOL = {"rtol": 1e-11, "atol": 1e-11}


def _step(name: str, backend: str, seeds, gains=None, networks=None) -> ControlStep:
    J = torch.tensor(VEH.J, dtype=torch.float64)
    cp = ControllerParams(name=name, gains=gains or GeometricGains())
    ctrl = make_controller(cp, networks or NetworksParams(), VEH.m, J, VEH.g)
    alloc = Allocator(rotor_positions(VEH.d_h, VEH.d_v), 1.37e-5, 0.0105, VEH.omega_min, VEH.omega_max)
    return ControlStep(ctrl, alloc, 0.002, list(seeds), backend)


def _states(B: int, k: int) -> torch.Tensor:
    """Plausible plant outputs ``(B, 18)``: near the figure-eight, tilted, rotating."""
    g = torch.Generator().manual_seed(100 + k)
    r = lambda *s: torch.randn(*s, generator=g, dtype=torch.float64)  # noqa: E731
    R = rotvec_to_rotmat(0.3 * r(B, 3))
    return torch.cat([0.2 * r(B, 3) + torch.tensor([0, 0, -2.0]), r(B, 3), R.flatten(-2), 0.5 * r(B, 3)], -1)


@pytest.mark.parametrize("name", ["geometric", "adaptive"])
@pytest.mark.parametrize("B", [1, 5])
def test_compiled_period_equals_eager_over_several_steps(name, B):
    seeds = range(3, 3 + B)
    eager, compiled = _step(name, "eager", seeds), _step(name, "compiled", seeds)
    traj = figure8(center=(0, 0, -2), size=2.0, period=10.0)
    with torch.inference_mode():
        for k in range(4):  # the weights carried from step to step must agree too
            xd, b1d = traj(0.1 * k)
            y = _states(B, k)
            (w_e, blk_e), (w_c, blk_c) = eager(y, xd, b1d), compiled(y, xd, b1d)
            torch.testing.assert_close(w_c, w_e, **TOL)
            torch.testing.assert_close(blk_c, blk_e, **TOL)
            for a, b in zip(compiled.state, eager.state, strict=True):
                torch.testing.assert_close(a, b, **TOL)
    assert blk_e.shape == (B, len(BLOCK_COLUMNS))
    if name == "adaptive":
        assert float(blk_e[:, BLOCK_COLUMNS.index("norm_W1")].max()) > 0  # the weights did move


def test_gains_are_inputs_of_the_compiled_graph_not_constants():
    # one artifact (same cache key) serves a gain sweep: other gains give the eager result of those gains
    gains = GeometricGains(kx=9.0, kv=3.0, kR=4.0, kOmega=1.5)
    nets = NetworksParams(position=NetworkParams(gamma_w=2.0, c=0.5))
    e, c = _step("adaptive", "eager", [0], gains, nets), _step("adaptive", "compiled", [0], gains, nets)
    default = _step("adaptive", "eager", [0])
    xd, b1d = figure8(center=(0, 0, -2), size=2.0, period=10.0)(0.3)
    y = _states(1, 0)
    with torch.inference_mode():
        (we, be), (wc, bc), (wd, _) = e(y, xd, b1d), c(y, xd, b1d), default(y, xd, b1d)
    torch.testing.assert_close(wc, we, **TOL)
    torch.testing.assert_close(bc, be, **TOL)
    assert not torch.allclose(we, wd)  # the gains changed the control, so the check has teeth


def test_cache_key_follows_the_structure_not_the_numbers():
    J = torch.tensor(VEH.J, dtype=torch.float64)

    def key(nets, gains=None):
        ctrl = make_controller(ControllerParams(gains=gains or GeometricGains()), nets, VEH.m, J, VEH.g)
        return aot.cache_key(ctrl.structure())

    base = NetworksParams()
    assert key(base) == key(base, GeometricGains(kx=1.0))
    assert key(base) == key(dataclasses.replace(base, position=NetworkParams(gamma_w=1.0)))
    assert key(base) != key(dataclasses.replace(base, position=NetworkParams(activation="tanh")))
    assert key(base) != key(dataclasses.replace(base, position=NetworkParams(hidden=12)))
    assert key(base) != key(dataclasses.replace(base, attitude=NetworkParams(features="rotmat")))


def test_closed_loop_on_the_compiled_backend_flies_like_the_eager_one():
    wind = WindConf(speed=8.0, turbulence="light", gust=GustConf(start=0.5, duration=0.5)).model()
    traj = figure8(center=(0, 0, -2), size=2.0, period=10.0)
    sim = SimParams(duration=1.5, transient=0.5, seed=2)
    runs = {
        b: fly(VEH, ControllerParams(), NetworksParams(), traj, wind, dataclasses.replace(sim, backend=b), batch=2)
        for b in ("eager", "compiled")
    }
    te, tc = (runs[b].timeseries.drop(columns=["saturated"]) for b in ("eager", "compiled"))
    # 750 steps of a stable loop amplify the 1e-13 per-step differences only mildly
    torch.testing.assert_close(torch.tensor(tc.to_numpy()), torch.tensor(te.to_numpy()), rtol=1e-8, atol=1e-9)
    assert list(runs["compiled"].summary["status"]) == ["ok", "ok"]


def test_unknown_backend_fails_before_anything_runs():
    with pytest.raises(ConfigError, match=r"sim\.backend = 'jit': allowed values are \['eager', 'compiled'\]"):
        SimParams(backend="jit").validate()


@pytest.mark.parametrize("name", ["geometric", "adaptive"])
def test_parameter_vector_matches_its_documented_layout(name):
    # the law unpacks p by position: every named entry must hold the number of that name
    gains = GeometricGains(kx=11.0, kv=4.0, kR=7.0, kOmega=2.0)
    nets = NetworksParams(
        position=NetworkParams(gamma_w=2.5, gamma_v=0.3, kappa=0.02, W_max=20.0, V_max=21.0, c=0.7),
        attitude=NetworkParams(features="euler", gamma_w=0.05, gamma_v=0.004, kappa=0.2, W_max=4.0, c=0.9),
    )
    J = torch.tensor(VEH.J, dtype=torch.float64)
    ctrl = make_controller(ControllerParams(name=name, gains=gains), nets, VEH.m, J, VEH.g)
    p = dict(zip(type(ctrl).PARAMETERS, ctrl.parameters(0.004).tolist(), strict=True))
    expected = {"m": VEH.m, "g": VEH.g, "J_1": VEH.J[0], "J_3": VEH.J[2], "kx": 11.0, "kOmega": 2.0}
    if name == "adaptive":
        expected |= {"c_1": 0.7, "gamma_w_1": 2.5, "gamma_v_1": 0.3, "kappa_1": 0.02, "W_max_1": 20.0}
        expected |= {"V_max_1": 21.0, "c_2": 0.9, "gamma_w_2": 0.05, "kappa_2": 0.2, "W_max_2": 4.0, "dt": 0.004}
    assert {k: p[k] for k in expected} == expected


def test_a_law_that_cannot_be_traced_fails_with_the_way_out(tmp_path, monkeypatch):
    # a Python branch on a tensor value has no graph: the error says so and names the eager backend
    class Branchy(torch.nn.Module):
        def forward(self, y):
            return (y * 2 if bool(y.sum() > 0) else y,)

    monkeypatch.setenv("QUADNN_CACHE", str(tmp_path))
    with pytest.raises(RuntimeError, match=r"compiling the branchy law failed .*sim\.backend=eager"):
        aot.compiled(Branchy(), (torch.ones(3, 2, dtype=torch.float64),), [True], "k", "branchy law")
    assert not list(tmp_path.glob("*.pt2"))  # nothing half-written is left to be loaded later
