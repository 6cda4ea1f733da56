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
AOTInductor build (:mod:`quadnn.aot`); both run exactly this function.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import torch
from torch import Tensor, nn

from quadnn import aot, layout, tree
from quadnn.allocation import AllocationParams, Allocator, allocate_desaturating
from quadnn.batchlast import to_last
from quadnn.params import BACKENDS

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


def block_columns(controller: Any) -> list[str]:
    """Names of the columns of ``block`` for ``controller``."""
    return CORE_COLUMNS + list(controller.log_columns()) + METRIC_COLUMNS


class PeriodParams(NamedTuple):
    controller: Any  # the controller's parameters(dt) pytree
    allocation: AllocationParams


class Period(nn.Module):
    """The law of ``controller`` followed by the allocation; see the module docstring."""

    def __init__(self, controller: Any, allocate_fn: Any = allocate_desaturating) -> None:
        super().__init__()
        self.controller, self.allocate = controller, allocate_fn
        self.extra = tuple(controller.log_columns())

    def forward(self, y: Tensor, xd: Tensor, b1d: Tensor, p: PeriodParams, state: Any) -> tuple[Tensor, Tensor, Any]:
        x, v, R, Omega = layout.state_parts(y)
        out, nxt = self.controller.law(x, v, R, Omega, xd, b1d, state, p.controller)
        omega, sat, yaw_lost, authority = self.allocate(out.f, out.M, p.allocation)
        if hasattr(self.controller, "on_allocation"):  # (optional in the protocol)
            thrust = p.allocation.C_T_prime * (omega * omega).sum(-1)  # N, what the rotor speeds give
            nxt = self.controller.on_allocation(state, nxt, authority, thrust)
        block = torch.cat(
            [
                out.ex, out.ev, out.eR, out.eOmega, out.Psi[:, None], out.f[:, None], out.M, omega,
                sat[:, None].to(y.dtype), yaw_lost[:, None], out.Delta1_bar, out.Delta2_bar, out.dDelta1_bar,
                out.Rc.flatten(-2), out.Omega_c, out.dOmega_c,
                *([torch.stack([out.extra[k] for k in self.extra], -1)] if self.extra else []),
                torch.linalg.vector_norm(out.ex, dim=-1, keepdim=True),
                torch.linalg.vector_norm(out.eR, dim=-1, keepdim=True),
            ],
            dim=-1,
        )  # fmt: skip
        return omega, block, nxt


#: batches from this size run the batch-last artifact (quadnn.batchlast), smaller ones the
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
    ``(C, B)`` buffers, not contiguous). ``backend="compiled"`` loads (first builds, about a minute) the AOTInductor
    artifact (for one vehicle a static-shape one); the reference jets may be unbatched (``(5, 3)``, ``(3, 3)``). From
    :data:`BATCH_LAST_MIN` vehicles the artifact is batch-last and a batch of more than
    :data:`CHUNK` runs as :func:`chunk_slices`, one call and one batch-last state per chunk.
    """

    def __init__(
        self, controller: Any, allocator: Allocator, dt: float, seeds: Sequence[int], backend: str = "eager"
    ) -> None:
        if backend not in BACKENDS:
            raise ValueError(f"sim.backend = {backend!r}: allowed values are {list(BACKENDS)}")
        self.B = len(seeds)
        self.p = PeriodParams(controller.parameters(dt), allocator.parameters())
        self.columns = block_columns(controller)
        self.module = Period(controller, allocator.fn)
        self.allocation = allocator.mode
        self.backend = backend
        self._state = controller.initial_state(seeds)  # (the eager backend's)
        self.build_seconds = 0.0  # one-off compile time (0 when loaded from the cache)
        self.graph_sha256 = ""  # content hash of the compiled artifact (compiled backend)
        self._y_in: Tensor | None = None  # the inputs _views() last saw, and its views of them
        self._b1d_in: Tensor | None = None
        self._y_view = self._b1d_view = torch.empty(0)
        if backend == "compiled":
            leaves, self._spec = tree.flatten(self._state)
            # public for a loop that calls the artifact itself (quadnn.native_loop): the parameters'
            # flat leaves, the vehicle slices of the chunks, and each chunk's state leaves
            self.param_leaves, _ = tree.flatten(self.p)
            self.fn = self._compiled(controller)
            # the state as the artifact takes it, kept from step to step: per chunk of vehicles
            # (one chunk of all of them batch-first), its flat leaves, the batched ones
            # (*r, len(chunk)) in a batch-last artifact (quadnn.batchlast)
            self._state_last = self.fn.in_last[len(self.param_leaves) + 3 :]
            self.slices = chunk_slices(self.B, CHUNK) if self.fn.batch_last else [slice(0, self.B)]
            self.chunk_states = [
                [to_last(t[s]) if b else t for t, b in zip(leaves, self._state_last, strict=True)] for s in self.slices
            ]

    def _compiled(self, controller: Any) -> aot.FlatRunner:
        # one vehicle gets a static-shape artifact (its intermediates on the C stack: a sixth of
        # the call's fixed cost, quadnn.aot.STATIC_CONFIGS); otherwise trace with a batch > 1 so
        # the batch axis stays symbolic
        static = self.B == 1
        B = 1 if static else max(self.B, 2)
        y = torch.zeros(B, layout.N_STATES, dtype=torch.float64)
        y[:, layout.OUT["R"]] = torch.eye(3, dtype=torch.float64).flatten()  # R = I
        state = tree.map_tensors(lambda s: s[:1].expand(B, *s.shape[1:]).contiguous(), self._state)
        b1d = torch.eye(3, dtype=torch.float64).expand(B, 3, 3).contiguous()  # as __call__ passes it
        example = (y, torch.zeros(B, 5, 3, dtype=torch.float64), b1d)
        last = self.B >= BATCH_LAST_MIN
        structure = (controller.structure(), self.allocation, str(self._spec), last, "static" if static else "dynamic")
        runner = aot.compiled(
            self.module,
            (*example, self.p, state),
            (True, True, True, False, True),
            aot.cache_key(structure, controller.plugins()),
            f"{controller.name} control period",
            batch_last=last,
            static=static,
        )
        self.build_seconds, self.graph_sha256 = runner.build_seconds, runner.sha256
        return runner

    @property
    def state(self) -> Any:
        """The controller's state (a pytree of ``(B, ...)`` tensors; compiled: the chunks joined, copies)."""
        if self.backend == "eager":
            return self._state
        leaves = [
            torch.cat([c[i] for c in self.chunk_states], -1).movedim(-1, 0) if b else self.chunk_states[0][i]
            for i, b in enumerate(self._state_last)
        ]
        return tree.unflatten(leaves, self._spec)

    def _views(self, y: Tensor, b1d: Tensor) -> tuple[Tensor, Tensor]:
        """``y``'s state columns and ``b1d`` expanded to the batch: views, kept while the caller
        passes the same tensors (the loop passes the plant's output buffer and a fixed heading
        every period; two view ops are ~4 us of a one-vehicle period's ~20)."""
        if y is not self._y_in:
            self._y_in, self._y_view = y, y[:, layout.STATE]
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
