"""An exported graph rewritten so that the batch axis is the last, contiguous one of every tensor.

The maths is written batch-first, ``(*b, 3)`` (one vehicle's vectors contiguous), and Inductor
lays out and loops over every intermediate in that logical order: its vector lanes then run
along 3- or 10-wide component axes, mostly masked. :func:`batch_last` re-runs the graph of
``torch.export`` op by op (a :class:`torch.fx.Interpreter`) on tensors whose logical shape is
``(*r, B)`` instead of ``(B, *r)``, rewriting each ATen op's dimension arguments and the
broadcasting of unbatched operands; exporting that run gives a graph whose loops vectorise
across vehicles. The public shapes are unchanged: the module's inputs and outputs are
batch-first, and the transposition happens in the first and last loops of the graph.

Which tensors carry the batch axis is read from the export's shape metadata: the batched
inputs' leading dimension is one symbol ``s``, and a tensor is batched iff its leading dimension
is ``s``. An op the rewrite does not know, or one that would mix vehicles (a reduction or slice
over the batch axis), raises :class:`UnsupportedError`; :mod:`quadnn.compiled.aot` then compiles the graph as
it is. ``tests/test_batchlast.py`` checks each rule against the batch-first op.
"""

from __future__ import annotations

import operator
from collections.abc import Sequence
from typing import Any

import torch
from torch import Tensor
from torch.fx import Interpreter, Node

aten = torch.ops.aten


class UnsupportedError(NotImplementedError):
    """The graph holds an op (or a use of one) the batch-last rewrite does not cover."""


def _dim(d: int, rank: int) -> int:
    """Batch-first axis ``d`` of a rank-``rank`` batched tensor -> its batch-last axis."""
    d %= rank
    return rank - 1 if d == 0 else d - 1


def _lift(t: Any, rank: int) -> Any:
    """An unbatched operand of a batched op with ``rank`` axes, aligned for batch-last broadcasting:
    a lower-rank tensor aligns with the trailing component axes, so it gets a unit batch axis;
    a full-rank one (leading size 1 against the batch) has that axis moved last."""
    if not isinstance(t, Tensor) or t.dim() == 0:
        return t
    if t.dim() < rank:
        return t.unsqueeze(-1)
    return t.movedim(0, -1)


#: ops without a pointwise tag that act elementwise on broadcast operands
_ELEMENTWISE = {aten.where.self, aten.clamp.Tensor, aten.clamp.default, aten._to_copy.default, aten.copy.default}
_REDUCTIONS = {aten.sum.dim_IntList, aten.amax.default, aten.amin.default, aten.any.dim, aten.any.dims,
               aten.argmax.default, aten.argmin.default}  # fmt: skip
_FACTORIES = {aten.full.default, aten.zeros.default, aten.ones.default, aten.empty.memory_format}
_FOLLOW = {aten.clone.default, aten.alias.default, aten.full_like.default, aten.zeros_like.default,
           aten.ones_like.default, aten.empty_like.default}  # fmt: skip


class _BatchLast(Interpreter):
    """Runs an exported graph on batch-last tensors (see the module docstring)."""

    def __init__(self, gm: torch.fx.GraphModule, symbol: Any) -> None:
        super().__init__(gm)
        self.symbol = symbol

    def batched(self, node: Any) -> bool:
        val = node.meta.get("val") if isinstance(node, Node) else None
        if not isinstance(val, Tensor) or val.dim() == 0:
            return False
        syms = [isinstance(n, torch.SymInt) and self.symbol in n.node.expr.free_symbols for n in val.shape]
        if any(syms[1:]):
            raise UnsupportedError(f"{node.target}: the batch axis is not leading in shape {tuple(val.shape)}")
        return syms[0] and not self.merged(node)

    def merged(self, node: Any) -> bool:
        """Whether ``node``'s leading axis is the batch axis merged with others (``n * s``: what
        ``matmul`` of a batched ``(B, n, k)`` by an unbatched ``(k, m)`` folds to before its ``mm``)."""
        val = node.meta.get("val") if isinstance(node, Node) else None
        if not isinstance(val, Tensor) or val.dim() == 0 or not isinstance(val.shape[0], torch.SymInt):
            return False
        expr = val.shape[0].node.expr
        return self.symbol in expr.free_symbols and expr != self.symbol

    def run_node(self, n: Node) -> Any:
        if n.op != "call_function":
            return super().run_node(n)
        args, kwargs = self.fetch_args_kwargs_from_env(n)
        if n.target is aten._assert_tensor_metadata.default:
            return None  # its recorded strides are the batch-first ones
        if n.target is torch.ops.higher_order.cond:
            return _cond(self, list(args))
        if n.target is operator.getitem and isinstance(args[0], (tuple, list)):
            return args[0][args[1]]  # one output of a cond (already batch-last)
        op: Any = n.target
        inputs = [a for a in n.all_input_nodes if isinstance(a.meta.get("val"), Tensor)]
        if self.merged(n) or any(self.merged(a) for a in inputs):
            return _folded(self, n, list(args))
        if not any(self.batched(a) for a in inputs) and not self.batched(n):
            return op(*args, **kwargs)  # nothing per vehicle: as traced
        return _rewrite(self, n, list(args), kwargs)


def _cond(run: _BatchLast, args: list) -> Any:
    """``torch.cond(pred, true_fn, false_fn, operands)``: each branch's graph rewritten batch-last the
    same way (its operands are the rewritten ones); the predicate is one unbatched boolean."""
    pred, true_gm, false_gm, operands = args
    if isinstance(pred, Tensor) and pred.dim() > 0:
        raise UnsupportedError(f"cond: a predicate of shape {tuple(pred.shape)}")

    def branch(gm: torch.fx.GraphModule) -> Any:
        return lambda *ops: tuple(_BatchLast(gm, run.symbol).run(*ops))

    # the operator itself, not torch.cond, which in eager runs it under dynamo (it cannot trace an fx
    # Interpreter); under export the operator traces each branch with make_fx
    return torch.ops.higher_order.cond(pred, branch(true_gm), branch(false_gm), tuple(operands))


def _rank(node: Any) -> int:
    return node.meta["val"].dim()


def _rewrite(run: _BatchLast, n: Node, args: list, kwargs: dict) -> Any:
    """The batch-last form of one op with a batched operand or result."""
    op, src = n.target, n.args
    if isinstance(op, torch._ops.OpOverload) and (torch.Tag.pointwise in op.tags or op in _ELEMENTWISE):
        if not run.batched(n):
            raise UnsupportedError(f"{op}: unbatched result of batched operands")
        rank = _rank(n)
        lifted = [a if run.batched(s) else _lift(a, rank) for a, s in zip(args, src, strict=False)]
        lifted += args[len(lifted) :]
        return op(*lifted, **kwargs)
    if op in _FOLLOW:
        return op(*args, **kwargs)
    if op is aten.sym_size.int:
        return args[0].shape[_dim(args[1], _rank(src[0]))]
    x_rank = _rank(src[0]) if isinstance(src[0], Node) and "val" in src[0].meta else 0
    if op is aten.any.default:  # whether any vehicle (the predicate of a cond): the same in any layout
        return op(*args, **kwargs)
    if op in _REDUCTIONS or op is aten.linalg_vector_norm.default:
        return _reduction(run, n, args, kwargs, x_rank)
    return _structural(run, n, args, kwargs, x_rank)


def _product(a: Tensor, b: Tensor) -> Tensor:
    """Batch-last matrix product ``(n, k, B) x (k, m, B or 1) -> (n, m, B)``: a broadcast product and a
    sum over ``k``, as :func:`quadnn.so3.matmul` batch-first (fused into Inductor's loops, no GEMM call)."""
    return (a.unsqueeze(2) * b.unsqueeze(0)).sum(1)


class _Folded:
    """A batched ``(B, n, k)`` tensor as ``matmul`` folds it to ``(B * n, k)``, held batch-last and
    unfolded, ``(n, k, B)``: only the fold's ``mm`` by an unbatched matrix and the unfold use it."""

    def __init__(self, t: Tensor) -> None:
        self.t = t


def _folded(run: _BatchLast, n: Node, args: list) -> Any:
    """``view (B, n, k) -> (B n, k)``, ``mm`` by an unbatched ``(k, m)``, ``view (B n, m) -> (B, n, m)``:
    the three ops of ``matmul`` with one unbatched operand, as one broadcast product and sum over ``k``."""
    op, x = n.target, args[0]
    views = (aten.view.default, aten._unsafe_view.default, aten.reshape.default)
    src = n.args[0]
    if op in views and run.batched(src) and _rank(src) == 3 and _rank(n) == 2:
        return _Folded(x)  # (n, k, B)
    if op is aten.mm.default and isinstance(x, _Folded) and not run.batched(n.args[1]) and not run.merged(n.args[1]):
        return _Folded(_product(x.t, args[1].unsqueeze(-1)))  # (n, k, B) x (k, m, 1) -> (n, m, B)
    if op in views and isinstance(x, _Folded) and run.batched(n) and _rank(n) == 3:
        if tuple(x.t.shape[:2]) != tuple(n.meta["val"].shape[1:]):
            raise UnsupportedError(f"{op}: a fold unfolded to another shape {tuple(n.meta['val'].shape)}")
        return x.t
    raise UnsupportedError(f"{op}: the batch axis merged with another (shape {tuple(n.meta['val'].shape)})")


def _reduction(run: _BatchLast, n: Node, args: list, kwargs: dict, rank: int) -> Any:
    position = 2 if n.target is aten.linalg_vector_norm.default else 1
    dims = kwargs.pop("dim", None) if position >= len(args) else args[position]
    if dims is None or (not isinstance(dims, int) and len(dims) == 0) or not run.batched(n):
        raise UnsupportedError(f"{n.target}: a reduction over the batch axis")
    single = isinstance(dims, int)
    new = [_dim(d, rank) for d in ([dims] if single else dims)]
    if rank - 1 in new:
        raise UnsupportedError(f"{n.target}: a reduction over the batch axis")
    value = new[0] if single else new
    if position < len(args):
        args[position] = value
    else:
        kwargs["dim"] = value
    op: Any = n.target
    return op(*args, **kwargs)


def _whole(args: list) -> bool:
    """Whether ``slice.Tensor``'s arguments take the whole batch axis: ``x[:]``, a view of all of it."""
    dim, start, end, step = (list(args[1:]) + [0, None, None, 1][len(args) - 1 :])[:4]
    return dim == 0 and start in (0, None) and (end is None or end >= 2**62) and step == 1


def _shape(shape: Sequence[Any]) -> list[Any]:
    """A batch-first shape argument ``(B, *r)`` -> ``(*r, B)``."""
    return [*shape[1:], shape[0]]


def _structural(run: _BatchLast, n: Node, args: list, kwargs: dict, rank: int) -> Any:
    """Views, indexing and joins: their axis and shape arguments moved with the batch axis."""
    op, x = n.target, args[0]
    out_rank = _rank(n) if run.batched(n) else -1
    if op in (aten.view.default, aten._unsafe_view.default, aten.reshape.default) and run.batched(n.args[0]):
        return aten.reshape.default(x, _shape(args[1]))
    if op in _FACTORIES and out_rank > 0:
        return op(_shape(args[0]), *args[1:], **kwargs)
    if op is aten.expand.default and out_rank > 0:
        base = x if run.batched(n.args[0]) else _lift(x, out_rank)
        return aten.expand.default(base, _shape(args[1]))
    if op is aten.unsqueeze.default and out_rank > 0 and args[1] % out_rank != 0:
        return aten.unsqueeze.default(x, _dim(args[1], out_rank))
    if op is aten.squeeze.dims and out_rank > 0 and all(d % rank != 0 for d in args[1]):
        return aten.squeeze.dims(x, [_dim(d, rank) for d in args[1]])
    if op in (aten.select.int, aten.index_select.default) and out_rank > 0 and args[1] % rank != 0:
        return op(x, _dim(args[1], rank), *args[2:])
    if op is aten.index.Tensor and out_rank > 0:  # x[:, .., idx] with one 1-D index: an index_select
        where = [i for i, t in enumerate(args[1]) if t is not None]
        if len(where) == 1 and where[0] > 0 and args[1][where[0]].dim() == 1 and run.batched(n.args[0]):
            return aten.index_select.default(x, _dim(where[0], rank), args[1][where[0]])
    if op is aten.slice.Tensor and out_rank > 0 and (args[1] if len(args) > 1 else 0) % rank != 0:
        return aten.slice.Tensor(x, _dim(args[1], rank), *args[2:])
    if op is aten.slice.Tensor and out_rank > 0 and _whole(args):  # x[:] (a cond's branch keeps them)
        return x
    parts: Any = n.args[0]
    if op is aten.cat.default and out_rank > 0 and all(run.batched(s) for s in parts):
        return aten.cat.default(x, _dim(args[1] if len(args) > 1 else 0, out_rank))
    if op is aten.permute.default and out_rank > 0 and args[1][0] % rank == 0:
        perm = [d % rank for d in args[1]]
        return aten.permute.default(x, [p - 1 for p in perm[1:]] + [rank - 1])
    if op is aten.diagonal.default and out_rank > 0:
        offset, d1, d2 = (list(args[1:]) + [0, 0, 1][len(args) - 1 :])[:3]
        if d1 % rank and d2 % rank:  # the diagonal comes out last, after the batch axis: swap them
            return aten.diagonal.default(x, offset, _dim(d1, rank), _dim(d2, rank)).movedim(-1, -2)
    if op is aten.gather.default and out_rank > 0 and run.batched(n.args[0]) and run.batched(n.args[2]):
        if args[1] % rank != 0:  # x.gather(d, idx) along a component axis
            return aten.gather.default(x, _dim(args[1], rank), args[2])
    if op is aten.bmm.default and run.batched(n.args[0]) and run.batched(n.args[1]):
        return _product(x, args[1])
    if op in (aten.slice_scatter.default, aten.select_scatter.default) and out_rank > 0:
        # x[:, .., a:b] = src (or x[:, .., i] = src): the batch axis of both moved last
        dim = args[2] if len(args) > 2 else kwargs.pop("dim", 0)
        if run.batched(n.args[0]) and run.batched(n.args[1]) and dim % rank != 0:
            return op(x, args[1], _dim(dim, rank), *args[3:], **kwargs)
    raise UnsupportedError(f"{op} with args {n.args}")


def batch_last(ep: torch.export.ExportedProgram, batched: Sequence[bool]) -> _Module:
    """A module computing ``ep`` (flat tensor inputs and outputs, no parameters) batch-last inside.

    ``batched[i]`` says whether the i-th user input has the (dynamic) batch size as its first
    axis. The module takes and returns its batched tensors batch-last, ``(*r, B)`` contiguous
    (:func:`to_last`; ``out_batched`` flags its outputs), the others as ``ep`` does; export it
    again (batch axis last) and compile it to get the vectorised graph. Raises
    :class:`UnsupportedError` on the first op it cannot rewrite, when the module is first run (or traced).
    """
    ep = ep.run_decompositions()
    gm, specs = ep.graph_module, ep.graph_signature.input_specs
    user = torch.export.graph_signature.InputKind.USER_INPUT
    places = [p for p, s in zip(gm.graph.find_nodes(op="placeholder"), specs, strict=True) if s.kind == user]
    if len(places) != len(batched):
        raise UnsupportedError(f"{len(places)} user inputs, {len(batched)} batch flags")
    # lifted constants (index lists, tensors made in the code): unbatched, fed as the export holds them
    fixed = {i: {**ep.constants, **ep.state_dict}[s.target] for i, s in enumerate(specs) if s.kind != user}
    first = next(p for p, b in zip(places, batched, strict=True) if b).meta["val"].shape[0]
    symbol = next(iter(first.node.expr.free_symbols))
    return _Module(gm, symbol, list(batched), fixed, len(specs))


class _Module(torch.nn.Module):
    """``ep``'s graph on batch-last leaves: batched inputs and outputs are ``(*r, B)``."""

    def __init__(self, gm: torch.fx.GraphModule, symbol: Any, batched: list[bool], fixed: dict, n: int) -> None:
        super().__init__()
        self.gm, self.symbol, self.batched, self.fixed, self.n = gm, symbol, batched, fixed, n
        outputs = gm.graph.find_nodes(op="output")[0].args[0]
        self.out_batched: list[bool] = [_BatchLast(gm, symbol).batched(o) for o in outputs]

    def placeholders(self, leaves: Sequence[Tensor]) -> list[Tensor]:
        """Every input of ``gm`` in order: the user's ``leaves``, the lifted constants in their places."""
        user = iter(leaves)
        return [self.fixed[i] if i in self.fixed else next(user) for i in range(self.n)]

    def forward(self, *leaves: Tensor) -> tuple[Tensor, ...]:
        return tuple(o.contiguous() for o in _BatchLast(self.gm, self.symbol).run(*self.placeholders(leaves)))


def to_last(t: Tensor) -> Tensor:
    """``(B, *r) -> (*r, B)``, contiguous (a copy)."""
    return t.movedim(0, -1).contiguous()
