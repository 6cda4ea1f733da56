"""The batch-last rewrite of exported graphs (quadnn.compiled.batchlast) against the batch-first graph.

Each rule is checked by exporting a small function of batch-first tensors, running its
batch-last form (eagerly, no compiling) on the same numbers moved to ``(*r, B)``, and moving the
result back. The rewrite only moves axes and broadcast dimensions, so elementwise results are
equal bit for bit; reductions may sum in another order (last-bit differences, 1e-15 relative).
"""

from __future__ import annotations

import pytest
import torch

from quadnn import layout, tree
from quadnn.allocation import Allocator, rotor_positions
from quadnn.compiled import aot
from quadnn.compiled.batchlast import UnsupportedError, batch_last, to_last
from quadnn.config import build, compose_config
from quadnn.controllers import make_controller
from quadnn.controllers.model import believed
from quadnn.params import ControllerParams, NetworksParams, Vehicle
from quadnn.period import ControlStep
from quadnn.so3 import rotvec_to_rotmat

B = 5
G = torch.Generator().manual_seed(7)


def _r(*shape: int) -> torch.Tensor:
    return torch.randn(*shape, generator=G, dtype=torch.float64)


class _Fn(torch.nn.Module):
    def __init__(self, fn) -> None:
        super().__init__()
        self.fn = fn

    def forward(self, *args):
        return self.fn(*args)


def _both(fn, args: tuple, batched: tuple[bool, ...]) -> tuple[list[torch.Tensor], list[torch.Tensor]]:
    """``fn`` on ``args`` batch-first, and its batch-last rewrite on the same numbers, moved back."""
    dim = torch.export.Dim("batch", min=1, max=1 << 20)
    shapes = (tuple({0: dim} if b else None for b in batched),)
    ep = torch.export.export(_Fn(fn), args, dynamic_shapes=shapes, strict=False)
    module = batch_last(ep, batched)
    # the reference: the decomposed graph the rewrite reads (the same ATen ops), run batch-first;
    # decomposing once, not twice, takes ~50 s off the sensed EKF period's case
    ref = list(module.gm(*module.placeholders(args)))
    out = module(*(to_last(a) if b else a for a, b in zip(args, batched, strict=True)))
    back = [o.movedim(-1, 0) if b else o for o, b in zip(out, module.out_batched, strict=True)]
    return ref, back


def _check(fn, args: tuple, batched: tuple[bool, ...], exact: bool = True) -> None:
    ref, out = _both(fn, args, batched)
    for r, o in zip(ref, out, strict=True):
        assert o.shape == r.shape
        if exact:
            assert torch.equal(o, r)
        else:
            torch.testing.assert_close(o, r, rtol=1e-15, atol=1e-15)


@pytest.mark.slow
def test_unbatched_operands_broadcast_as_they_did_batch_first():
    # (3,) aligns with the last component axis; (1, 3, 3) has a unit axis against the batch;
    # a 0-d tensor broadcasts anywhere
    fn = lambda x, c, d, s: (x * c + d) / s - torch.where(x > 0, c, -d)  # noqa: E731
    _check(fn, (_r(B, 3, 3), _r(3), _r(1, 3, 3), torch.tensor(2.0, dtype=torch.float64)), (True, False, False, False))


@pytest.mark.slow
def test_reductions_over_component_axes():
    def fn(x):
        return (
            x.sum(-1), x.sum((-1, -2)), x.sum(1, keepdim=True), x.amax(-1), x.amin(1),
            (x > 0).any(-1), torch.linalg.vector_norm(x, dim=-1), torch.linalg.vector_norm(x, dim=(1, 2)),
            x.argmax(-1), x.argmin(1), x.gather(-1, x.argmax(-1, keepdim=True)),
        )  # fmt: skip

    _check(fn, (_r(B, 3, 4),), (True,), exact=False)


@pytest.mark.slow
def test_views_indexing_and_joins():
    def fn(x, v, c):
        return (
            x.reshape(x.shape[0], 9), x.flatten(-2), x[:, 1], x[..., 1:], x[:, :, [2, 0, 1]],
            x.mT, x.permute(0, 2, 1), torch.diagonal(x, dim1=-2, dim2=-1), x.unsqueeze(-1), v[:, None, :],
            x[:, :1].squeeze(1), torch.cat([v, x[:, 0]], -1), torch.stack([v, v * 2], -1), torch.stack([v, v], 1),
            torch.linalg.cross(v, x[:, 1]), c.expand(x.shape[0], 3), torch.ones_like(v[..., :1]),
            torch.roll(v, 1, -1), x.unbind(-1)[2],
        )  # fmt: skip

    _check(fn, (_r(B, 3, 3), _r(B, 3), _r(3)), (True, True, False))


@pytest.mark.slow
def test_matrix_products_and_slice_assignment():
    # an estimator's covariance maths: batched @ batched (bmm), batched @ unbatched and back (matmul
    # folds the batch into the rows for its mm), unbatched @ batched, and blocks written in place
    def fn(p, a, w):
        out = torch.zeros(p.shape[0], 5, 5, dtype=p.dtype)
        out[:, 0:3, 1:4] = a @ p[:, :3, :3]
        out[:, 4] = p[:, 0]
        return p @ p.mT, p @ w, w.mT @ p @ w, a @ w[:3, :3], out

    _check(fn, (_r(B, 5, 5), _r(B, 3, 3), _r(5, 5)), (True, True, False), exact=False)


@pytest.mark.slow
@pytest.mark.parametrize("flags", [(0.0, 1.0, 0.0, 0.0, 1.0), (0.0,) * 5], ids=["some set", "none set"])
def test_a_branch_on_whether_any_vehicle_is_flagged_runs_batch_last(flags):
    # the EKF's update as a torch.cond on "some vehicle's fix arrived": the predicate is the one reduction
    # over the vehicles allowed (any), each branch's graph is rewritten batch-last, and either outcome
    # equals the batch-first graph's (the taken branch: the flagged vehicles updated, the others kept)
    def fn(p, r, fresh):
        def update(p, r, fresh):
            u = p[:, :3, :] + r[:, :, None]
            return torch.where(fresh[:, :, None] > 0, p - u.mT @ u, p), fresh * r

        def keep(p, r, fresh):
            return p.clone(), torch.zeros_like(r)

        return torch.ops.higher_order.cond((fresh > 0).any(), update, keep, (p * 2.0, r, fresh))

    fresh = torch.tensor(flags, dtype=torch.float64)[:, None]
    ref, out = _both(fn, (_r(B, 5, 5), _r(B, 3), fresh), (True, True, True))
    for r, o in zip(ref, out, strict=True):
        torch.testing.assert_close(o, r, rtol=1e-15, atol=1e-15)
    assert torch.equal(out[1][0], torch.zeros(3, dtype=torch.float64)) and (out[1].abs().sum() > 0) == any(flags)


@pytest.mark.parametrize(
    "fn",
    [lambda x: x.sum(0), lambda x: x.mean((0, 1)), lambda x: x[:1] * 2, lambda x: x.sum()],
    ids=["sum over vehicles", "mean over vehicles", "slice of vehicles", "sum of all"],
)
@pytest.mark.slow
def test_ops_that_mix_vehicles_are_refused(fn):
    with pytest.raises(UnsupportedError):
        _both(fn, (_r(B, 3),), (True,))


VEH = Vehicle()


def _period(name: str, networks=None) -> tuple[aot._Flat, list[torch.Tensor], list[bool]]:
    """A control period's flat module and example leaves, as :class:`quadnn.period.ControlStep` traces it."""
    ctrl = make_controller(VEH, ControllerParams(name=name), networks)
    alloc = Allocator(rotor_positions(VEH.d_h, VEH.d_v), 1.37e-5, 0.0105, VEH.omega_min, VEH.omega_max)
    return _traced(ControlStep(ctrl, alloc, 0.002, list(range(3, 3 + B)), "eager"))


def _sensed_period(*overrides: str) -> tuple[aot._Flat, list[torch.Tensor], list[bool]]:
    """The paper scenario's period with the sensors, estimator and delay of ``overrides``."""
    run = build(compose_config(["experiment=paper_scenario", *overrides]))
    v, C_T_prime, C_TQ = believed(run.vehicle, run.controller.model)
    alloc = Allocator(rotor_positions(v.d_h, v.d_v), C_T_prime, C_TQ, v.omega_min, v.omega_max)
    seeds = list(range(3, 3 + B))
    sensing = run.sensing.start(seeds, torch.full((B, 4), 880.0, dtype=torch.float64))
    return _traced(ControlStep(make_controller(v, run.controller), alloc, 0.002, seeds, "eager", sensing))


def _traced(step: ControlStep) -> tuple[aot._Flat, list[torch.Tensor], list[bool]]:
    R = rotvec_to_rotmat(0.3 * _r(B, 3))
    rotors = 880.0 + 50.0 * _r(B, 4)  # omega_r, rad/s
    y = torch.cat([0.2 * _r(B, 3) + torch.tensor([0, 0, -2.0]), _r(B, 3), R.flatten(-2), 0.5 * _r(B, 3), rotors], -1)
    assert y.shape[1] == layout.N_STATES
    y = torch.cat([y, 0.1 * _r(B, step.n_y - layout.N_STATES)], -1)  # with sensing: rates and sensor noise
    args = (y, _r(B, 5, 3), rotvec_to_rotmat(_r(B, 3)), step.p, step.full_state)
    leaves, spec = tree.flatten(args)
    flags = [b for a, b in zip(args, (True, True, True, False, True), strict=True) for _ in tree.flatten(a)[0]]
    return aot._Flat(step.module, spec), leaves, flags


@pytest.mark.slow
@pytest.mark.parametrize(
    "name, networks",
    [
        ("geometric", None),
        ("adaptive", None),
        ("geometric_integral", None),
        ("l1", None),
        ("adaptive", NetworksParams({"architecture": "deep", "hidden": [6, 5]}, {"architecture": "rbf"})),
        ("adaptive", NetworksParams({"architecture": "linear"}, {"architecture": "none"})),
    ],
    ids=["geometric", "adaptive", "geometric_integral", "l1", "deep+rbf", "linear+none"],
)
def test_a_whole_control_period_runs_batch_last(name, networks):
    """Every op of the four controllers and the network architectures has a rule (no
    UnsupportedError), and the batch-last period gives the batch-first numbers to 1e-13."""
    _period_check(*_period(name, networks))


def _period_check(flat: aot._Flat, leaves: list[torch.Tensor], flags: list[bool]) -> None:
    """The batch-last period against the batch-first one, to 1e-13: only sums over components run
    in another order, last-bit differences of values up to ~1e3 (the sensed periods: 7.1e-15 at most,
    measured 2026-12-23)."""
    ref, out = _both(flat, tuple(leaves), tuple(flags))
    for r, o in zip(ref, out, strict=True):
        torch.testing.assert_close(o, r, rtol=1e-13, atol=1e-13)


@pytest.mark.slow
@pytest.mark.parametrize(
    "overrides",
    [["sensing=indoor"], ["sensors=mocap", "estimator=complementary", "sim.compute_delay=0.002"]],
    ids=["ekf", "complementary"],
)
def test_a_sensed_control_period_runs_batch_last(overrides):
    """The sensors, both filters (their covariance products, blocks written in place, the attitude
    error's logarithm) and the command queue have rules too: 1,000 vehicles flying ``sensing=indoor``
    get the vectorised artifact (docs/speed.md), with the batch-first numbers to 1e-13."""
    _period_check(*_sensed_period(*overrides))
