"""One control period as one pure function of tensors, run eagerly or compiled ahead of time.

``Period.forward(y, xd, b1d, p, state) -> (omega, block, next_state)`` evaluates the
controller's law (its approximators included) on the plant outputs, allocates rotor speeds and
packs what the log and the metrics need into one ``block``:

- ``y (B, >= 18)``: plant outputs, the states first (:data:`quadnn.layout.STATES`);
- ``xd (B, 5, 3)``, ``b1d (B, 3, 3)``: the reference jets;
- ``p``: :class:`PeriodParams`, the controller's ``parameters(dt)`` and the allocation's, by name;
- ``state``: the controller's per-vehicle state (any pytree), returned advanced by one period;
- ``block (B, len(columns))``, the columns named by :func:`block_columns`.

:class:`ControlStep` holds the state and runs the eager module (the reference) or its
AOTInductor build (:mod:`quadnn.compiled.aot`); both run exactly this function.
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence
from typing import NamedTuple

import torch
from torch import Tensor, nn

from quadnn import layout, tree
from quadnn.allocation import Allocate, AllocationParams, Allocator, allocate_desaturating
from quadnn.compiled import aot
from quadnn.compiled.batchlast import to_last
from quadnn.controllers.protocol import Controller
from quadnn.estimators.common import whiten
from quadnn.estimators.protocol import Estimate
from quadnn.params import BACKENDS
from quadnn.sensing import Sensing
from quadnn.sensors.protocol import Truth
from quadnn.sensors.suite import measure_all
from quadnn.so3 import matmul, rotmat_to_rotvec
from quadnn.tree import PyTree

V3 = ("1", "2", "3")
#: the block's columns every controller produces, in order; the controller's own
#: ``log_columns()`` follow, then :data:`METRIC_COLUMNS`
CORE_COLUMNS = (
    [f"ex_{i}" for i in V3] + [f"ev_{i}" for i in V3] + [f"eR_{i}" for i in V3] + [f"eOmega_{i}" for i in V3]
    + ["Psi", "f"] + [f"M_{i}" for i in V3] + [f"omega_{j}" for j in ("1", "2", "3", "4")] + ["saturated"]
    + ["yaw_given_up"]
    + [f"Delta1_bar_{i}" for i in V3] + [f"Delta2_bar_{i}" for i in V3] + [f"dDelta1_bar_{i}" for i in V3]
    + [f"Rc_{i}{j}" for i in V3 for j in V3] + [f"Omega_c_{i}" for i in V3] + [f"dOmega_c_{i}" for i in V3]
)  # fmt: skip
#: for the online metrics only, not logged
METRIC_COLUMNS = ["ex_norm", "eR_norm"]


def block_columns(controller: Controller, sensing: Sensing | None = None) -> list[str]:
    """Names of the columns of ``block`` for ``controller`` (and the sensing part, :func:`sensing_columns`)."""
    extra = sensing_columns(sensing) if sensing is not None else []
    return CORE_COLUMNS + list(controller.log_columns()) + extra + METRIC_COLUMNS


#: the period's input with sensing: the states, der(v), der(Omega), then the sensors' noise
SENSED = {
    "a": slice(layout.N_STATES, layout.N_STATES + 3),
    "dOmega": slice(layout.N_STATES + 3, layout.N_STATES + 6),
    "noise": slice(layout.N_STATES + 6, None),
}


def input_columns(sensing: Sensing | None) -> int:
    """Columns of the period's input ``y``: the states, then (sensing) the rates and the sensors' noise."""
    return layout.N_STATES if sensing is None else SENSED["noise"].start + sensing.suite.n_noise


class PeriodParams(NamedTuple):
    controller: PyTree  # the controller's parameters(dt)
    allocation: AllocationParams
    sensing: PyTree = ()  # (sensors' parameters, estimator's parameters); () in the ideal world


class SensedState(NamedTuple):
    """The period's state when sensors, an estimator or a compute delay are in the loop."""

    sensors: tuple  # each sensor's state (the world's: sample-and-hold, latency buffers)
    estimator: PyTree  # the estimator's state (the flight computer's)
    queue: Tensor  # (B, hold, 4) rad/s, the commands not yet at the rotors, oldest first
    controller: PyTree  # the controller's state


def sensing_columns(sensing: Sensing) -> list[str]:
    """The block's columns of the sensing part: every sensor's measurement, then the estimate's error
    against the truth (``est_ex`` m, ``est_ev`` m/s, ``est_eR`` rad: ``log(R^T R_hat)``), its bias
    estimates and, for an estimator with a covariance, ``nees`` (the position, velocity and attitude
    error's normalised estimation error squared, 9 degrees of freedom)."""
    est = [f"est_{q}_{i}" for q in ("ex", "ev", "eR") for i in V3]
    nees = ["nees"] if sensing.estimator.covariance else []
    return [*sensing.suite.columns, *est, *(f"bg_hat_{i}" for i in V3), *(f"ba_hat_{i}" for i in V3), *nees]


class Period(nn.Module):
    """The law of ``controller`` followed by the allocation; see the module docstring."""

    def __init__(
        self, controller: Controller, allocate_fn: Allocate = allocate_desaturating, sensing: Sensing | None = None
    ) -> None:
        super().__init__()
        self.controller, self.allocate, self.sensing = controller, allocate_fn, sensing
        self.extra = tuple(controller.log_columns())

    def forward(
        self, y: Tensor, xd: Tensor, b1d: Tensor, p: PeriodParams, state: PyTree
    ) -> tuple[Tensor, Tensor, PyTree]:
        if self.sensing is None:  # the ideal world: the controller reads the plant's state
            return self._control(*layout.state_parts(y), xd, b1d, p, state, [])
        s = self.sensing
        x, v, R, Omega = layout.state_parts(y)
        truth = Truth(x, v, R, Omega, y[:, SENSED["a"]], y[:, SENSED["dOmega"]])
        z, sensor_state = measure_all(s.sensors, truth, y[:, SENSED["noise"]], state.sensors, p.sensing[0])
        est, est_state = s.estimator.estimate(z, truth, state.estimator, p.sensing[1])
        extra = [*z.values(), *estimate_error(est, truth)]
        ctrl = state.controller
        if self.controller.acceleration == "accelerometer":  # dv from the estimate's a
            ctrl = self.controller.with_acceleration(ctrl, est.a)
        omega, block, ctrl = self._control(est.x, est.v, est.R, est.Omega, xd, b1d, p, ctrl, extra)
        # the command queue: what reaches the rotors this period (and, split, in its first part)
        full = torch.cat([state.queue, omega[:, None]], 1)  # (B, hold + 1, 4), oldest first
        late = full[:, full.shape[1] - 1 - s.q]  # the command of period k - q
        applied = torch.cat([full[:, full.shape[1] - 2 - s.q], late], -1) if s.split > 0 else late
        # outputs dense (copies of the strided views): the native loop takes an artifact's outputs
        # only dense, and a batch's views of the queue are not
        return applied.contiguous(), block, SensedState(sensor_state, est_state, full[:, 1:].contiguous(), ctrl)

    def _control(
        self, x: Tensor, v: Tensor, R: Tensor, Omega: Tensor, xd: Tensor, b1d: Tensor, p: PeriodParams, state: PyTree,
        extra: list[Tensor],
    ) -> tuple[Tensor, Tensor, PyTree]:  # fmt: skip
        """The law on the state the flight computer has, the allocation, and the block."""
        out, nxt = self.controller.law(x, v, R, Omega, xd, b1d, state, p.controller)
        omega, sat, yaw_lost, authority = self.allocate(out.f, out.M, p.allocation)
        thrust = p.allocation.C_T_prime * (omega * omega).sum(-1)  # N, what the rotor speeds give
        nxt = self.controller.on_allocation(state, nxt, authority, thrust)
        block = torch.cat(
            [
                out.ex, out.ev, out.eR, out.eOmega, out.Psi[:, None], out.f[:, None], out.M, omega,
                sat[:, None].to(x.dtype), yaw_lost[:, None], out.Delta1_bar, out.Delta2_bar, out.dDelta1_bar,
                out.Rc.flatten(-2), out.Omega_c, out.dOmega_c,
                *([torch.stack([out.extra[k] for k in self.extra], -1)] if self.extra else []),
                *extra,
                torch.linalg.vector_norm(out.ex, dim=-1, keepdim=True),
                torch.linalg.vector_norm(out.eR, dim=-1, keepdim=True),
            ],
            dim=-1,
        )  # fmt: skip
        return omega, block, nxt


def estimate_error(est: Estimate, truth: Truth) -> list[Tensor]:
    """The estimate against the truth, as :func:`sensing_columns` names them: ``(B, 3)`` x 5 (and ``(B, 1)``)."""
    ex, ev = est.x - truth.x, est.v - truth.v
    eR = rotmat_to_rotvec(matmul(truth.R.transpose(-1, -2), est.R))  # R_hat = R Exp(eR)
    out = [ex, ev, eR, est.b_gyro, est.b_accel]
    if est.P.shape[-1] >= 9:  # the error state [dx, dv, dtheta] with R = R_hat Exp(dtheta): dtheta = -eR
        e = torch.cat([-ex, -ev, -eR], -1)[..., None]  # e^T P^-1 e = |L^-1 e|^2, P = L L^T
        w = whiten(est.P[:, :9, :9], e)
        out.append((w * w).sum((-1, -2))[:, None])
    return out


#: batches from this size run the batch-last artifact (quadnn.compiled.batchlast), smaller ones the
#: batch-first one. The adaptive period's call, batch-first against batch-last, on the 2-core
#: AVX-512 box of docs/speed.md's sitting: 59 against 100 us at B = 1, 10.0 against 12.8 us
#: per vehicle at 8, 5.8 against 6.2 at 16, 2.9 against 2.7 at 64, 2.4 against 2.0 at 256 (best of
#: 7 rounds; an earlier box crossed over below 16). The crossover lies between 16 and 64; 16
#: keeps the tests' batch-last cases small at a cost of < 7 % in that range
BATCH_LAST_MIN = 16
#: a batch-last batch larger than this runs as equal chunks of at most this many vehicles, one
#: artifact call each: a call's ~200 intermediates (B doubles each, or a few times that) then
#: stay in the core's caches. The adaptive period alone at 5,000 vehicles, in one call against
#: chunks of 512: 3.0-3.4 against 2.4-2.9 us per vehicle (six paired runs on docs/speed.md's box;
#: 256 and 1,024 were slower than 512: per-call fixed cost against cache misses)
CHUNK = 512


def chunk_slices(B: int, size: int) -> list[slice]:
    """``B`` vehicles as ``ceil(B / size)`` consecutive slices of equal size (within one)."""
    n = max(1, -(-B // size))
    edges = [B * i // n for i in range(n + 1)]
    return [slice(a, b) for a, b in zip(edges[:-1], edges[1:], strict=True)]


class ControlStep:
    """The controller of a batch of ``len(seeds)`` vehicles, one :class:`Period` per call.

    ``control(y, xd, b1d) -> (omega (B, 4), block (B, len(columns)))`` advances the state by
    one period (from a batch-last artifact both are transposed views of ``(4, B)`` and
    ``(C, B)`` buffers, not contiguous). ``backend="compiled"`` loads (first builds: 20 s to a
    few minutes) the AOTInductor artifact (for one vehicle a static-shape one, whose outputs the next
    call of any step on it overwrites, as :meth:`quadnn.plant.Plant.step` reuses its output:
    clone what you keep; the carried state stays each step's own); the reference jets may be
    unbatched (``(5, 3)``, ``(3, 3)``). From
    :data:`BATCH_LAST_MIN` vehicles the artifact is batch-last and a batch of more than
    :data:`CHUNK` runs as :func:`chunk_slices`, one call and one batch-last state per chunk.
    """

    def __init__(
        self, controller: Controller, allocator: Allocator, dt: float, seeds: Sequence[int], backend: str = "eager",
        sensing: Sensing | None = None,
    ) -> None:  # fmt: skip
        if backend not in BACKENDS:
            raise ValueError(f"sim.backend = {backend!r}: allowed values are {list(BACKENDS)}")
        self.B = len(seeds)
        self.sensing = sensing
        self.n_y = input_columns(sensing)
        self.columns = block_columns(controller, sensing)
        self.module = Period(controller, allocator.fn, sensing)
        self.allocation = allocator.mode
        self.backend = backend
        self._state = controller.initial_state(seeds)  # (the eager backend's)
        if sensing is None:
            self.p = PeriodParams(controller.parameters(dt), allocator.parameters())
        else:
            self.p = PeriodParams(
                controller.parameters(dt), allocator.parameters(),
                (sensing.suite.parameters(), sensing.estimator.parameters()),
            )  # fmt: skip
            hover = torch.as_tensor(sensing.hover, dtype=torch.float64).expand(self.B, 4)
            queue = hover[:, None, :].expand(self.B, sensing.hold, 4).contiguous()
            self._state = SensedState(
                sensing.suite.initial_state(self.B), sensing.estimator.initial_state(self.B), queue, self._state
            )
        self.build_seconds = 0.0  # one-off compile time (0 when loaded from the cache)
        self.graph_sha256 = ""  # content hash of the compiled artifact (compiled backend)
        self._y_in: Tensor | None = None  # the inputs _views() last saw, and its views of them
        self._b1d_in: Tensor | None = None
        self._y_view = self._b1d_view = torch.empty(0)
        if backend == "compiled":
            leaves, self._spec = tree.flatten(self._state)
            # public for a loop that calls the artifact itself (quadnn.compiled.native_loop): the parameters'
            # flat leaves, the vehicle slices of the chunks, and each chunk's state leaves
            self.param_leaves, _ = tree.flatten(self.p)
            self.fn = self._compiled(controller)
            self._holding = not self.fn.static  # whether the artifact's next run leaves our state alone (_hold)
            # the state as the artifact takes it, kept from step to step: per chunk of vehicles
            # (one chunk of all of them batch-first), its flat leaves, the batched ones
            # (*r, len(chunk)) in a batch-last artifact (quadnn.compiled.batchlast)
            self._state_last = self.fn.in_last[len(self.param_leaves) + 3 :]
            self.slices = chunk_slices(self.B, CHUNK) if self.fn.batch_last else [slice(0, self.B)]
            self.chunk_states = [
                [to_last(t[s]) if b else t for t, b in zip(leaves, self._state_last, strict=True)] for s in self.slices
            ]

    def _hold(self) -> None:
        """Make this step the holder of the static artifact's output buffers: the previous holder's
        carried state, which lives there, is first copied into its own memory (two one-vehicle
        flights of the same structure stepped in turn would otherwise carry each other's state)."""
        prev = self.fn.holder() if self.fn.holder is not None else None
        if isinstance(prev, ControlStep) and prev is not self:
            for chunk in prev.chunk_states:
                chunk[:] = [t.clone() for t in chunk]
            prev._holding = False
        self.fn.holder = weakref.ref(self)
        self._holding = True

    def _compiled(self, controller: Controller) -> aot.FlatRunner:
        # one vehicle gets a static-shape artifact (its intermediates on the C stack: a sixth of
        # the call's fixed cost, quadnn.compiled.aot.STATIC_CONFIGS); otherwise trace with a batch > 1 so
        # the batch axis stays symbolic
        static = self.B == 1
        B = 1 if static else max(self.B, 2)
        y = torch.zeros(B, self.n_y, dtype=torch.float64)
        y[:, layout.OUT["R"]] = torch.eye(3, dtype=torch.float64).flatten()  # R = I
        state = tree.map_tensors(lambda s: s[:1].expand(B, *s.shape[1:]).contiguous(), self._state)
        b1d = torch.eye(3, dtype=torch.float64).expand(B, 3, 3).contiguous()  # as __call__ passes it
        example = (y, torch.zeros(B, 5, 3, dtype=torch.float64), b1d)
        last = self.B >= BATCH_LAST_MIN
        structure: tuple = (controller.structure(), self.allocation, str(self._spec), last,
                            "static" if static else "dynamic")  # fmt: skip
        plugins = controller.plugins()
        if self.sensing is not None:  # the sensors', estimator's and queue's structure and sources
            s = self.sensing
            structure += (tuple((type(x).__qualname__, x.n_noise, getattr(x, "every", 1), getattr(x, "delay", 0))
                                for x in s.sensors), type(s.estimator).__qualname__, s.q, s.split)  # fmt: skip
            plugins += (*(type(x) for x in s.sensors), type(s.estimator))  # a plug-in's source too
        runner = aot.compiled(
            self.module,
            (*example, self.p, state),
            (True, True, True, False, True),
            aot.cache_key(structure, plugins),
            f"{controller.name} control period",
            batch_last=last,
            static=static,
        )
        self.build_seconds, self.graph_sha256 = runner.build_seconds, runner.sha256
        return runner

    @property
    def full_state(self) -> PyTree:
        """The period's state (a pytree of ``(B, ...)`` tensors; compiled: the chunks joined, copies):
        the controller's, or with sensing a :class:`SensedState`."""
        if self.backend == "eager":
            return self._state
        leaves = [
            torch.cat([c[i] for c in self.chunk_states], -1).movedim(-1, 0) if b else self.chunk_states[0][i]
            for i, b in enumerate(self._state_last)
        ]
        return tree.unflatten(leaves, self._spec)

    @property
    def state(self) -> PyTree:
        """The controller's state (see :attr:`full_state`)."""
        full = self.full_state
        return full.controller if self.sensing is not None else full

    def inputs(self, out: Tensor, noise: Tensor | None) -> Tensor:
        """The period's input ``y`` from the plant's output rows ``out (B, len(layout.READ))``: its states,
        and with sensing its rates and this period's sensor noise ``(B, n_noise)``."""
        if self.sensing is None:
            return out
        parts = [out[:, layout.STATE], out[:, layout.OUT["a"]], out[:, layout.OUT["dOmega"]]]
        return torch.cat(parts if noise is None else [*parts, noise], -1)

    def _views(self, y: Tensor, b1d: Tensor) -> tuple[Tensor, Tensor]:
        """``y``'s state columns and ``b1d`` expanded to the batch: views, kept while the caller
        passes the same tensors (the loop passes the plant's output buffer and a fixed heading
        every period; two view ops are ~4 us of a one-vehicle period's ~20)."""
        if y is not self._y_in:
            self._y_in, self._y_view = y, y[:, : self.n_y]
        if b1d is not self._b1d_in:
            self._b1d_in, self._b1d_view = b1d, b1d.expand(self.B, 3, 3)
        return self._y_view, self._b1d_view

    def __call__(self, y: Tensor, xd: Tensor, b1d: Tensor) -> tuple[Tensor, Tensor]:
        B = self.B
        xd = xd.expand(B, 5, 3)
        if self.backend == "eager":
            omega, block, self._state = self.module(y, xd, b1d.expand(B, 3, 3), self.p, self._state)
            return omega, block
        # the artifact reads dense inputs, flat: the states (plant outputs may carry diagnostics
        # after them), xd, b1d, the parameters' leaves, the state's
        y, b1d = self._views(y, b1d)
        if not self._holding:
            self._hold()
        if not self.fn.batch_last:  # one call on the whole batch
            omega, block, *self.chunk_states[0] = self.fn.run(
                y.contiguous(), xd.contiguous(), b1d.contiguous(), *self.param_leaves, *self.chunk_states[0]
            )
            return omega, block
        # outputs are returned as transposes, (B, 4) and (B, C) views of (4, B) and (C, B) rows:
        # no transposing copy, and a column of the block (what the metrics and the monitor read)
        # is a contiguous row. One chunk: the whole batch, unsliced (three slices cost ~5 % of a
        # 512-vehicle call on the hot path)
        if len(self.slices) == 1:
            omega, block, *self.chunk_states[0] = self.fn.run(
                to_last(y), to_last(xd), to_last(b1d), *self.param_leaves, *self.chunk_states[0]
            )
            return omega.T, block.T
        # a reference shared by the batch (stride 0) is laid out once per chunk length, not per
        # chunk (chunks are equal within one); a reference per vehicle is sliced per chunk
        shared = xd.stride(0) == 0 and b1d.stride(0) == 0
        refs: dict[int, tuple[Tensor, Tensor]] = {}
        omegas, blocks = [], []
        for k, s in enumerate(self.slices):
            key = s.stop - s.start if shared else k
            if key not in refs:
                refs[key] = to_last(xd[s]), to_last(b1d[s])
            omega, block, *self.chunk_states[k] = self.fn.run(
                to_last(y[s]), *refs[key], *self.param_leaves, *self.chunk_states[k]
            )
            omegas.append(omega)
            blocks.append(block)
        return torch.cat(omegas, -1).T, torch.cat(blocks, -1).T
