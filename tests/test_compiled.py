"""The compiled backend (torch.export + AOTInductor) against the eager reference it is traced from.

Expected numbers come from the eager functions themselves; the tolerance 1e-11 covers Inductor's
reassociation of floating-point sums (measured differences ~1e-13 on these magnitudes), far
below anything physical. The first run of this file compiles its artifacts (~30 s each) into
the user cache (quadnn.cache); later runs load them.
"""

from __future__ import annotations

import dataclasses
import sys

import pytest
import torch

from flights import make_run
from quadnn import layout, period, tree
from quadnn.allocation import Allocator, rotor_positions
from quadnn.compiled import aot
from quadnn.config import GustConf, WindConf
from quadnn.controllers import GeometricController, make_controller
from quadnn.nn import ARCHITECTURES
from quadnn.params import ConfigError, ControllerParams, GeometricGains, NetworksParams, SimParams, Vehicle
from quadnn.period import BATCH_LAST_MIN, ControlStep, chunk_slices
from quadnn.simulation import fly
from quadnn.so3 import rotvec_to_rotmat
from quadnn.trajectory import figure8

pytestmark = pytest.mark.slow  # each new artifact compiles for ~30 s
VEH = Vehicle()
TOL = {"rtol": 1e-11, "atol": 1e-11}


def _step(name: str, backend: str, seeds, gains=None, networks=None, controller=None) -> ControlStep:
    cp = ControllerParams(name=name, gains=gains or GeometricGains())
    ctrl = controller or make_controller(VEH, cp, networks)
    alloc = Allocator(rotor_positions(VEH.d_h, VEH.d_v), 1.37e-5, 0.0105, VEH.omega_min, VEH.omega_max)
    return ControlStep(ctrl, alloc, 0.002, list(seeds), backend)


def _states(B: int, k: int) -> torch.Tensor:
    """Plausible plant states ``(B, 22)``: near the figure-eight, tilted, rotating, rotors near hover."""
    g = torch.Generator().manual_seed(100 + k)
    r = lambda *s: torch.randn(*s, generator=g, dtype=torch.float64)  # noqa: E731
    R = rotvec_to_rotmat(0.3 * r(B, 3))
    rotors = 880.0 + 50.0 * r(B, 4)
    return torch.cat([0.2 * r(B, 3) + torch.tensor([0, 0, -2.0]), r(B, 3), R.flatten(-2), 0.5 * r(B, 3), rotors], -1)


def _assert_period_close(compiled: ControlStep, eager: ControlStep, out_c: tuple, out_e: tuple) -> None:
    """Rotor speeds, log block and the carried state of one period agree to :data:`TOL`. Rotor
    speeds as thrusts (``omega^2``): ``omega = sqrt(T / C'_T)`` has an infinite slope at the lower
    limit ``omega_min = 0``, where a thrust of round-off (4e-16 N) is 6e-6 rad/s."""
    (w_c, blk_c), (w_e, blk_e) = out_c, out_e
    torch.testing.assert_close(w_c * w_c, w_e * w_e, rtol=TOL["rtol"], atol=TOL["atol"] * VEH.omega_max**2)
    cols = [i for i, c in enumerate(eager.columns) if not c.startswith("omega_")]
    torch.testing.assert_close(blk_c[:, cols], blk_e[:, cols], **TOL)
    for a, b in zip(tree.flatten(compiled.state)[0], tree.flatten(eager.state)[0], strict=True):
        torch.testing.assert_close(a, b, **TOL)


def _net(**kw) -> dict:
    """A network config node (the schema's open mapping) with the default position values and ``kw``."""
    return {**NetworksParams().position, **kw}


# B = 1: the static-shape artifact (quadnn.compiled.aot.STATIC_CONFIGS), every controller; B = 3
# (adaptive only, the largest graph): the dynamic batch-first one; BATCH_LAST_MIN: the batch-last one,
# for adaptive and l1 only. The geometric law is a part of the adaptive one (its ops a subset) and
# geometric_integral adds elementwise clamps only; each of the four periods' batch-last rewrite is
# held to the batch-first numbers op by op in tests/test_batchlast.py (1e-13), so a batch-last
# compile of those two (~2 min each on the 2-core box) would check no further op
CASES = [(n, 1) for n in ("geometric", "adaptive", "geometric_integral", "l1")]
CASES += [(n, BATCH_LAST_MIN) for n in ("adaptive", "l1")]


@pytest.mark.parametrize(("name", "B"), [*CASES, ("adaptive", 3)])
def test_compiled_period_equals_eager_over_several_steps(name, B):
    seeds = range(3, 3 + B)
    eager, compiled = _step(name, "eager", seeds), _step(name, "compiled", seeds)
    traj = figure8(center=(0, 0, -2), size=2.0, period=10.0)
    with torch.inference_mode():
        for k in range(4):  # the weights carried from step to step must agree too
            xd, b1d = traj(0.1 * k)
            y = _states(B, k)
            (w_e, blk_e), out_c = eager(y, xd, b1d), compiled(y, xd, b1d)
            _assert_period_close(compiled, eager, out_c, (w_e, blk_e))
    assert blk_e.shape == (B, len(eager.columns))
    # from BATCH_LAST_MIN vehicles the batch-last layout (quadnn.compiled.batchlast), not the fallback
    assert compiled.fn.batch_last == (B >= BATCH_LAST_MIN)
    if name == "adaptive":
        assert float(blk_e[:, eager.columns.index("norm_W1")].max()) > 0  # the weights did move
    if name != "geometric":  # the controller's state moved, so carrying it is checked
        assert float(blk_e[:, eager.columns.index("Delta1_bar_1")].abs().max()) > 0


def test_chunk_slices_cover_the_batch_in_order_in_equal_chunks():
    for B, size in [(1, 512), (512, 512), (513, 512), (5000, 512), (10, 3), (7, 100)]:
        sl = chunk_slices(B, size)
        assert len(sl) == -(-B // size)  # as few calls as the size allows
        assert [i for s in sl for i in range(B)[s]] == list(range(B))  # every vehicle once, in order
        lengths = [s.stop - s.start for s in sl]
        assert max(lengths) <= size and max(lengths) - min(lengths) <= 1


def test_a_chunked_batch_runs_like_the_eager_one(monkeypatch):
    # 40 vehicles in chunks of 14/13/13 (CHUNK = 14 here; 512 by default) call the same
    # batch-last artifact three times a period; each chunk carries its own state
    monkeypatch.setattr(period, "CHUNK", 14)
    B, seeds = 40, range(7, 47)
    eager, compiled = _step("adaptive", "eager", seeds), _step("adaptive", "compiled", seeds)
    assert compiled.fn.batch_last and [s.stop - s.start for s in compiled.slices] == [13, 13, 14]
    traj = figure8(center=(0, 0, -2), size=2.0, period=10.0)
    with torch.inference_mode():
        for k in range(4):
            xd, b1d = traj(0.1 * k)
            y = _states(B, k)
            out_e, out_c = eager(y, xd, b1d), compiled(y, xd, b1d)
            _assert_period_close(compiled, eager, out_c, out_e)
        # a reference per vehicle (the chunks then take their own slices of it, not a shared copy)
        for k in range(4, 6):
            xd, b1d = traj(0.1 * k)
            xd = xd + 0.01 * torch.arange(B, dtype=torch.float64)[:, None, None]
            b1d = b1d.expand(B, 3, 3).contiguous()
            y = _states(B, k)
            out_e, out_c = eager(y, xd, b1d), compiled(y, xd, b1d)
            _assert_period_close(compiled, eager, out_c, out_e)
    assert out_c[1].shape == (B, len(eager.columns)) and out_c[0].shape == (B, 4)


def test_gains_are_inputs_of_the_compiled_graph_not_constants():
    # one artifact (same cache key) serves a gain sweep: other gains give the eager result of those gains
    gains = GeometricGains(kx_per_kg=9.0, kv_per_kg=3.0, kR=4.0, kOmega=1.5)
    nets = NetworksParams(position=_net(gamma_w=2.0, c=0.5))
    e, c = _step("adaptive", "eager", [0], gains, nets), _step("adaptive", "compiled", [0], gains, nets)
    default = _step("adaptive", "eager", [0])
    xd, b1d = figure8(center=(0, 0, -2), size=2.0, period=10.0)(0.3)
    y = _states(1, 0)
    with torch.inference_mode():
        (we, be), (wc, bc), (_, bd) = e(y, xd, b1d), c(y, xd, b1d), default(y, xd, b1d)
    torch.testing.assert_close(wc, we, **TOL)
    torch.testing.assert_close(bc, be, **TOL)
    fM = [e.columns.index(k) for k in ("f", "M_1", "M_2", "M_3")]  # (rotor speeds may both saturate)
    assert not torch.allclose(be[:, fM], bd[:, fM])  # the gains changed the control, so the check has teeth


def test_cache_key_follows_the_structure_not_the_numbers():
    def key(nets, gains=None):
        ctrl = make_controller(VEH, ControllerParams(gains=gains or GeometricGains()), nets)
        return aot.cache_key(ctrl.structure())

    base = NetworksParams()
    assert key(base) == key(base, GeometricGains(kx_per_kg=1.0))
    assert key(base) == key(dataclasses.replace(base, position=_net(gamma_w=1.0)))
    assert key(base) != key(dataclasses.replace(base, position=_net(activation="tanh")))
    assert key(base) != key(dataclasses.replace(base, position=_net(hidden=12)))
    assert key(base) != key(dataclasses.replace(base, attitude=_net(features="rotmat")))


def test_a_plug_ins_whole_file_keys_the_artifact(tmp_path, monkeypatch):
    """A plug-in outside the package is keyed by the file that defines it: an edit of a helper
    beside its class rebuilds (``inspect.getsource`` of the class alone, the key before
    2026-12-24, missed that edit)."""
    import importlib.util

    src = tmp_path / "my_plugin.py"

    def key_of(helper_body: str) -> str:
        src.write_text(f"def helper(x):\n    return {helper_body}\n\n\nclass Feature:\n    def f(self, x):\n"
                       "        return helper(x)\n")  # fmt: skip
        spec = importlib.util.spec_from_file_location("my_plugin", src)
        assert spec is not None and spec.loader is not None
        mod = importlib.util.module_from_spec(spec)
        monkeypatch.setitem(sys.modules, "my_plugin", mod)  # imported as a user imports it
        spec.loader.exec_module(mod)
        return aot.cache_key(("s",), [mod.Feature])

    a, b = key_of("x + 1"), key_of("x + 2")
    assert a != b and a == key_of("x + 1")  # the helper's edit, and back: the same key again
    assert aot.cache_key(("s",), []) not in (a, b)


def test_closed_loop_on_the_compiled_backend_flies_like_the_eager_one():
    wind = WindConf(speed=8.0, turbulence="light", gust=GustConf(start=0.5, duration=0.5)).model()
    traj = figure8(center=(0, 0, -2), size=2.0, period=10.0)
    sim = SimParams(duration=1.5, transient=0.5, seed=2)
    runs = {
        b: fly(make_run(trajectory=traj, wind=wind, sim=dataclasses.replace(sim, backend=b)), batch=2)
        for b in ("eager", "compiled")
    }
    te, tc = (runs[b].timeseries.drop(columns=["saturated"]) for b in ("eager", "compiled"))
    # 750 steps of a stable loop amplify the 1e-13 per-step differences only mildly
    torch.testing.assert_close(torch.tensor(tc.to_numpy()), torch.tensor(te.to_numpy()), rtol=1e-8, atol=1e-9)
    assert list(runs["compiled"].summary["status"]) == ["ok", "ok"]


def test_unknown_backend_fails_before_anything_runs():
    with pytest.raises(ConfigError, match=r"sim\.backend = 'jit': allowed values are \['eager', 'compiled'\]"):
        SimParams(backend="jit").validate()


@dataclasses.dataclass(frozen=True)
class GainsWithYawDamping(GeometricGains):
    """The one place the new gain is declared: a field of the gains dataclass."""

    k_yaw: float = 0.0  # N m s/rad, extra damping of the yaw rate


class YawDamped(GeometricController):
    """The geometric law plus ``-k_yaw Omega_3 b3``, read by name from the parameters."""

    name = "yaw_damped"

    def law(self, x, v, R, Omega, xd, b1d, state, p):
        out, nxt = super().law(x, v, R, Omega, xd, b1d, state, p)
        out.M = out.M - p.gains.k_yaw * Omega * torch.tensor([0.0, 0.0, 1.0], dtype=Omega.dtype)
        return out, nxt


def test_a_gain_added_in_one_place_reaches_both_backends():
    # eager and compiled agree for k_yaw = 0.8, and differ from k_yaw = 0 by exactly the added
    # term: -k_yaw Omega_3 changes M_3 and hence the rotor speeds. One vehicle: the static build, the
    # cheapest (a law's gains reach a static artifact as they reach a batched one: the same leaves)
    seeds, traj = [0], figure8(center=(0, 0, -2), size=2.0, period=10.0)
    mk = lambda k, backend: _step(  # noqa: E731
        "geometric", backend, seeds, controller=YawDamped(VEH.m, VEH.J, VEH.g, GainsWithYawDamping(k_yaw=k))
    )
    e, c, zero = mk(0.8, "eager"), mk(0.8, "compiled"), mk(0.0, "compiled")
    assert c.fn is zero.fn  # one artifact: the gain is an input of the graph
    xd, b1d = traj(0.2)
    y = _states(1, 3)
    with torch.inference_mode():
        we, be = e(y, xd, b1d)
        wc, bc = (t.clone() for t in c(y, xd, b1d))  # a static artifact's outputs last until its next call
        _, b0 = zero(y, xd, b1d)
    torch.testing.assert_close(bc, be, **TOL)
    torch.testing.assert_close(wc, we, **TOL)
    M3 = e.columns.index("M_3")
    Omega_3 = y[:, layout.OUTPUT_INDEX["Omega_3"]]
    torch.testing.assert_close(be[:, M3] - b0[:, M3], -0.8 * Omega_3, rtol=1e-12, atol=1e-12)
    assert any(n.endswith(".k_yaw") for n in tree.leaf_names(e.p))  # a named leaf, not a position


def test_one_vehicle_steps_flown_in_turn_on_one_artifact_carry_their_own_state():
    # one vehicle's static artifact returns its outputs in per-thread buffers that its next call
    # overwrites (quadnn.compiled.aot.FlatRunner.static): two steps of one structure called in turn
    # (two vehicles co-simulated one period at a time) each fly as the eager backend flies them.
    # Before ControlStep._hold, the second step's call replaced the first one's carried weights
    seeds, traj = ([3], [4]), figure8(center=(0, 0, -2), size=2.0, period=10.0)
    eager = [_step("adaptive", "eager", s) for s in seeds]
    compiled = [_step("adaptive", "compiled", s) for s in seeds]
    assert compiled[0].fn is compiled[1].fn and compiled[0].fn.static
    with torch.inference_mode():
        for k in range(3):
            xd, b1d = traj(0.1 * k)
            for i in (0, 1):
                y = _states(1, 10 * i + k)
                out_e = eager[i](y, xd, b1d)
                _assert_period_close(compiled[i], eager[i], compiled[i](y, xd, b1d), out_e)
    states = [tree.flatten(c.state)[0] for c in compiled]
    assert any(not torch.equal(a, b) for a, b in zip(*states, strict=True))  # two states, not one


def test_a_law_that_cannot_be_traced_fails_with_the_way_out(tmp_path, monkeypatch):
    # a Python branch on a tensor value has no graph: the error says so and names the eager backend
    class Branchy(torch.nn.Module):
        def forward(self, y):
            return (y * 2 if bool(y.sum() > 0) else y,)

    monkeypatch.setenv("QUADNN_CACHE", str(tmp_path))
    with pytest.raises(RuntimeError, match=r"compiling the branchy law failed .*sim\.backend=eager"):
        aot.compiled(Branchy(), (torch.ones(3, 2, dtype=torch.float64),), [True], "k", "branchy law")
    assert not list(tmp_path.rglob("*.pt2"))  # nothing half-written is left to be loaded later


def _architecture_pairs() -> list[tuple[str, str]]:
    """Every architecture but mlp (the tests above) once, two to an artifact (position, attitude):
    each batch-last build of the adaptive period takes ~2 min on the 2-core box, and the rules an
    architecture needs do not depend on its slot. "none", which holds no state, goes in the attitude
    slot, as the ablation uses it."""
    order = [a for a in sorted(ARCHITECTURES) if a not in ("mlp", "none")] + ["none"]
    if len(order) % 2:
        order.insert(-1, "mlp")  # an odd count: the last one beside mlp, "none" still in the attitude slot
    return [(order[i], order[i + 1]) for i in range(0, len(order), 2)]


@pytest.mark.parametrize(("position", "attitude"), _architecture_pairs())
def test_every_architecture_runs_the_same_on_both_backends(position, attitude):
    # the approximator protocol is all the period needs: another architecture's state and gains
    # pass through both backends untouched by hand
    nets = NetworksParams(position={"architecture": position}, attitude={"architecture": attitude, "features": "euler"})
    seeds, traj = range(4, 4 + BATCH_LAST_MIN), figure8(center=(0, 0, -2), size=2.0, period=10.0)
    eager, compiled = (_step("adaptive", b, seeds, networks=nets) for b in ("eager", "compiled"))
    with torch.inference_mode():
        for k in range(3):
            xd, b1d = traj(0.1 * k)
            y = _states(BATCH_LAST_MIN, k)
            (w_e, blk_e), out_c = eager(y, xd, b1d), compiled(y, xd, b1d)
            _assert_period_close(compiled, eager, out_c, (w_e, blk_e))
    assert compiled.fn.batch_last  # every architecture's ops have batch-last rules (quadnn.compiled.batchlast)
    assert any(c.startswith("norm_W") for c in eager.columns)  # weight norms named by the approximator
    assert float(blk_e[:, eager.columns.index("norm_W1")].max()) > 0  # it adapted
