"""One control period as one pure function of tensors, run eagerly or compiled ahead of time.

``Period.forward(y, xd, b1d, p, *state) -> (omega, block, *next_state)`` evaluates the
controller's law (its networks included) on the plant outputs, allocates rotor speeds and packs
what the log and the metrics need into one ``block``:

- ``y (B, 18)``: plant outputs ``x, v, vec(R)`` (row-major), ``Omega``;
- ``xd (B, 5, 3)``, ``b1d (B, 3, 3)``: the reference jets;
- ``p (P,)``: the controller's :meth:`parameters` followed by the allocation's;
- ``state``: the controller's per-vehicle state (the network weights), returned advanced by one
  period;
- ``block (B, len(BLOCK_COLUMNS))``.

:class:`ControlStep` holds the state and runs the eager module (the reference) or its
AOTInductor build (:mod:`quadnn.aot`); both run exactly this function.
"""

from __future__ import annotations

import torch
from torch import Tensor, nn

from quadnn import aot
from quadnn.allocation import Allocator, allocate

V3 = ("1", "2", "3")
BLOCK_COLUMNS = (
    [f"ex_{i}" for i in V3] + [f"ev_{i}" for i in V3] + [f"eR_{i}" for i in V3] + [f"eOmega_{i}" for i in V3]
    + ["Psi", "f"] + [f"M_{i}" for i in V3] + [f"omega_{j}" for j in ("1", "2", "3", "4")] + ["saturated"]
    + [f"Delta1_bar_{i}" for i in V3] + [f"Delta2_bar_{i}" for i in V3]
    + ["norm_W1", "norm_V1", "norm_W2", "norm_V2", "ex_norm", "eR_norm"]
)  # fmt: skip
N_LOGGED = len(BLOCK_COLUMNS) - 2  # the two norms are for the metrics only
BACKENDS = ("eager", "compiled")


class Period(nn.Module):
    """The law of ``controller`` followed by the allocation; see the module docstring."""

    def __init__(self, controller, n_controller_params: int) -> None:
        super().__init__()
        self.controller, self.nc = controller, n_controller_params

    def forward(self, y: Tensor, xd: Tensor, b1d: Tensor, p: Tensor, *state: Tensor):
        x, v, R, Omega = y[:, 0:3], y[:, 3:6], y[:, 6:15].unflatten(-1, (3, 3)), y[:, 15:18]
        out, nxt = self.controller.law(x, v, R, Omega, xd, b1d, state, p[: self.nc])
        pa = p[self.nc :]
        omega, sat = allocate(out.f, out.M, pa[3:].view(4, 4), pa[0], pa[1], pa[2])
        block = torch.cat(
            [
                out.ex, out.ev, out.eR, out.eOmega, out.Psi[:, None], out.f[:, None], out.M, omega,
                sat[:, None].to(y.dtype), out.Delta1_bar, out.Delta2_bar, out.weight_norms,
                torch.linalg.vector_norm(out.ex, dim=-1, keepdim=True),
                torch.linalg.vector_norm(out.eR, dim=-1, keepdim=True),
            ],
            dim=-1,
        )  # fmt: skip
        return (omega, block, *nxt)


class ControlStep:
    """The controller of a batch of ``len(seeds)`` vehicles, one :class:`Period` per call.

    ``control(y, xd, b1d) -> (omega (B, 4), block (B, len(BLOCK_COLUMNS)))`` advances the state
    by one period. ``backend="compiled"`` loads (first builds, about a minute) the AOTInductor
    artifact; the reference jets may be unbatched (``(5, 3)``, ``(3, 3)``).
    """

    def __init__(self, controller, allocator: Allocator, dt: float, seeds: list[int], backend: str = "eager") -> None:
        if backend not in BACKENDS:
            raise ValueError(f"sim.backend = {backend!r}: allowed values are {list(BACKENDS)}")
        self.B = len(seeds)
        pc = controller.parameters(dt)
        self.p = torch.cat([pc, allocator.parameters()])
        self.state = tuple(controller.initial_state(seeds))
        self.module = Period(controller, len(pc))
        self.backend = backend
        if backend == "eager":
            self.fn = self.module
        else:
            B = max(self.B, 2)  # trace with a batch > 1 so the batch axis stays symbolic
            y = torch.zeros(B, 18, dtype=torch.float64)
            y[:, 6:15] = torch.eye(3, dtype=torch.float64).flatten()  # R = I
            example = (
                y,
                torch.zeros(B, 5, 3, dtype=torch.float64),
                torch.eye(3, dtype=torch.float64).expand(B, 3, 3).contiguous(),
                self.p,
                *(s[:1].expand(B, *s.shape[1:]).contiguous() for s in self.state),
            )
            plugins = controller.plugins() if hasattr(controller, "plugins") else (type(controller),)
            key = aot.cache_key(controller.structure(), plugins)
            batched = [True, True, True, False] + [True] * len(self.state)
            self.fn = aot.compiled(self.module, example, batched, key, f"{controller.name} control period")

    def __call__(self, y: Tensor, xd: Tensor, b1d: Tensor) -> tuple[Tensor, Tensor]:
        B = self.B
        xd = xd.expand(B, 5, 3)
        b1d = b1d.expand(B, 3, 3)
        if self.backend == "compiled":  # the artifact reads dense inputs
            y, xd, b1d = y.contiguous(), xd.contiguous(), b1d.contiguous()
        omega, block, *nxt = self.fn(y, xd, b1d, self.p, *self.state)
        self.state = tuple(nxt)
        return omega, block
