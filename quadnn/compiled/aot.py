"""Ahead-of-time compilation of a control period: ``torch.export`` + AOTInductor, cached on disk.

The eager function is the reference; this backend traces exactly that function into one graph,
compiles it to a shared library with the system C++ compiler (gcc, OpenMP) and loads it with
``torch._inductor.aoti_load_package``. One call then replaces the ~400 small kernel launches of
an eager period (benchmarks/closed_loop.py measures both). Gains, masses and the time step are
inputs of the graph, not constants, so one artifact serves a whole gain sweep; what changes the
graph (controller, features, widths, activations, the code itself, torch, the CPU's vector
instruction set) is the cache key. Artifacts live in the per-user cache (:mod:`quadnn.cache`);
a file lock makes parallel sweep jobs compile each artifact once.

Inputs and outputs may be pytrees (NamedTuples of tensors): :func:`compiled` flattens them with
one generic function (:mod:`quadnn.tree`) and the artifact runs on the flat leaves.

Asked for (``batch_last=True``), the exported graph is rewritten batch-last before Inductor sees
it (:mod:`quadnn.compiled.batchlast`), so its loops run along the vehicles with full vector lanes; the
artifact's batched leaves are then ``(*r, B)`` (``FlatRunner.in_last`` / ``out_last``, recorded
in the ``.layout`` file beside the artifact). A graph with an op the rewrite does not cover
compiles batch-first, with a one-line note. Asked for (``static=True``, one vehicle), the graph
takes exactly the example's shapes and keeps its intermediates on the C stack
(:data:`STATIC_CONFIGS`), which removes most of a small call's fixed cost.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import hashlib
import inspect
import json
import os
import platform
import sys
import time
import warnings
import weakref
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import torch
from torch import Tensor

from quadnn import cache, tree
from quadnn.compiled import batchlast
from quadnn.locking import locked

PACKAGE = Path(__file__).resolve().parent.parent  # quadnn/
_LOADED: dict[str, FlatRunner] = {}


def cache_dir() -> Path:
    """Where the artifacts go: ``<quadnn cache>/aot``, checked private (:func:`quadnn.cache.private_dir`)."""
    return cache.private_dir("aot")


def _vec_isa() -> str:
    """The CPU's vector instruction set as torch sees it (``AVX2``, ``AVX512``...): Inductor emits
    code for the build machine's ISA, so a cache shared by a heterogeneous cluster keys on it."""

    return f"{platform.machine()}-{torch.backends.cpu.get_cpu_capability()}"


#: Inductor options of every build (part of what the sources' digest keys). ``memory_planning``:
#: the ~200 intermediates of a control period come from one pool per call instead of one
#: allocation each, which halves the fixed cost of a batch-last call (16 vehicles: ~70 against
#: ~135 us on the 2-core box) and takes ~10 % off one vehicle's period
INDUCTOR_CONFIGS: dict[str, object] = {"memory_planning": True}
#: and of every batch-last build: realize a per-vehicle value read by more than one op, or one
#: of more than 8 ops, instead of recomputing it inside each loop over a weight's elements (the
#: networks' update read ~6 such values per element). The adaptive period at 512 vehicles, on
#: the 2-core AVX2 box of docs/speed.md's sitting: 1.13-1.15 against 1.36-1.38 us per
#: vehicle (paired runs); it costs a batch-first period ~9 % (more views of the pool), hence only here
BATCH_LAST_CONFIGS: dict[str, object] = {"realize_reads_threshold": 1, "realize_cpu_opcount_threshold": 8}
#: and of a static-shape build (one vehicle, ``static=True``): every intermediate an array on the
#: C stack instead of a tensor viewed from a pool. The pool's ~100 views and the outputs' tensors
#: are the fixed cost of a call (malloc and TensorImpl for each): the adaptive period of one
#: vehicle, on the 2-core AVX2 box of docs/speed.md's sitting, 13 against 78 us a call.
#: Inductor stack-allocates only without its memory planning, only with static shapes and only
#: below 100 kB of intermediates (a graph over that, or with an extern kernel, falls back to heap
#: tensors, still correct)
STATIC_CONFIGS: dict[str, object] = {"memory_planning": False, "aot_inductor.allow_stack_allocation": True}

#: and of a graph with a branch (``torch.cond``: the EKF's update, only where a fix arrived):
#: torch 2.13's memory planning of a branch's buffers emits a wrapper that does not compile (a pool
#: or buffer used outside the scope it is declared in, 2026-12-25, with every ``memory_pool``),
#: so such a graph allocates each intermediate (~65 us more a batch-last call, docs/speed.md)
BRANCH_CONFIGS: dict[str, object] = {"memory_planning": False}

#: the modules (files and packages, relative to the package) whose code the traced control period
#: runs: their bytes key every artifact. tests/test_code_shape.py checks that every quadnn module the
#: period imports is here or in :data:`NOT_TRACED`, so a module added to the period cannot be
#: edited without a rebuild (before 2026-12-24 the sensors and estimators were missing: an edit
#: of the EKF flew the old artifact)
GRAPH_SOURCES = (
    "compiled/aot.py",
    "compiled/batchlast.py",
    "tree.py",
    "layout.py",
    "_layout_names.py",
    "period.py",
    "allocation.py",
    "so3.py",
    "jet.py",
    "controllers",
    "nn",
    "sensing.py",
    "sensors",
    "estimators",
)
#: modules the period imports whose code is not traced (the cache, config checks, registries, the
#: loader of the C helpers that the sensors' noise runs outside the graph)
NOT_TRACED = ("__init__.py", "compiled/__init__.py", "compiled/clib.py", "cache.py", "locking.py", "params.py",
              "ranges.py", "registry.py")  # fmt: skip


@functools.cache
def _graph_files() -> tuple[Path, ...]:
    """The files of :data:`GRAPH_SOURCES`, in a fixed order (listed once a process)."""
    files: list[Path] = []
    for name in GRAPH_SOURCES:
        files += [PACKAGE / name] if name.endswith(".py") else sorted((PACKAGE / name).rglob("*.py"))
    return tuple(files)


#: the last digest of the GRAPH_SOURCES files and the (mtime, size) stamps it is of
_GRAPH_DIGEST: tuple[tuple, bytes] = ((), b"")


def _graph_digest() -> bytes:
    """The digest of the :data:`GRAPH_SOURCES` files' bytes, hashed again only when a file's size or
    modification time changed (a stat each: ~0.1 ms for all, against ~5 ms to read them)."""
    global _GRAPH_DIGEST
    stamps = tuple((st.st_mtime_ns, st.st_size) for st in (f.stat() for f in _graph_files()))
    if _GRAPH_DIGEST[0] != stamps:
        h = hashlib.sha256()
        for f in _graph_files():
            h.update(f.read_bytes())
        _GRAPH_DIGEST = (stamps, h.digest())
    return _GRAPH_DIGEST[1]


def _source_digest(objects: Sequence[object]) -> str:
    """Hash of the quadnn sources a control period is traced from (:data:`GRAPH_SOURCES`) and
    of the files that define ``objects`` (the controller class, activations, features, sensors,
    estimators: user plug-ins may live outside the package).

    A plug-in is keyed by its whole file, not by ``inspect.getsource`` of its class: a helper
    beside the class is traced too, and ``getsource`` tokenizes the module per call (~20 ms each,
    ~0.3 s of a sensed flight's 13 plug-ins before 2026-12-24: more than the 3-s flight's periods
    cost in all). One defined in a file of :data:`GRAPH_SOURCES` adds nothing (hashed already);
    one without a file (a notebook cell) adds its source or its ``repr``."""
    h = hashlib.sha256(_graph_digest())
    seen = set(_graph_files())
    for obj in objects:
        target = obj if inspect.isclass(obj) or inspect.isfunction(obj) else type(obj)
        h.update(f"{getattr(target, '__module__', '')}.{getattr(target, '__qualname__', '')}".encode())
        try:
            path = Path(inspect.getsourcefile(target) or "").resolve()
        except (OSError, TypeError):  # a built-in, or defined where no file is
            path = Path()
        if path.is_file():
            if path not in seen:
                seen.add(path)
                h.update(path.read_bytes())
            continue
        try:
            h.update(inspect.getsource(target).encode())
        except (OSError, TypeError):
            h.update(repr(target).encode())
    return h.hexdigest()


def cache_key(structure: tuple, plugins: Sequence[object] = ()) -> str:
    """The artifact's name: what its graph depends on besides the input tensors."""
    parts = {
        "structure": repr(structure),
        "torch": torch.__version__,
        "isa": _vec_isa(),
        "python": sys.version_info[:2],
        "sources": _source_digest(plugins),
    }
    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()[:24]


class _Flat(torch.nn.Module):
    """``module`` on flat leaves: rebuilds the pytree arguments, flattens the outputs."""

    def __init__(self, module: torch.nn.Module, in_spec: tree.TreeSpec) -> None:
        super().__init__()
        self.module, self.in_spec = module, in_spec
        self.out_spec: tree.TreeSpec | None = None

    def forward(self, *leaves: torch.Tensor) -> tuple[torch.Tensor, ...]:
        out, self.out_spec = tree.flatten(self.module(*tree.unflatten(list(leaves), self.in_spec)))
        return tuple(out)


class FlatRunner:
    """A loaded artifact: :meth:`run` on the flat leaves of the traced arguments (``in_spec``) returns
    the flat outputs (``out_spec`` rebuilds them).

    In a batch-last artifact (:mod:`quadnn.compiled.batchlast`) the leaves flagged in ``in_last`` /
    ``out_last`` are ``(*r, B)`` contiguous (:func:`quadnn.compiled.batchlast.to_last`), not ``(B, *r)``;
    the caller converts (or keeps its state in that layout from step to step).
    """

    def __init__(
        self,
        run: Callable[..., list[torch.Tensor]],
        in_spec: tree.TreeSpec,
        out_spec: tree.TreeSpec,
        in_last: Sequence[bool] = (),
        out_last: Sequence[bool] = (),
    ):
        self.run, self.in_spec, self.out_spec = run, in_spec, out_spec
        self.in_last, self.out_last = list(in_last), list(out_last)
        self.batch_last = any(self.in_last)
        self.build_seconds = 0.0
        self.sha256 = ""  # of the loaded artifact, as recorded when it was built
        self.path: Path | None = None  # the artifact (.pt2), checked against its record when loaded
        # a static artifact returns its outputs in per-thread buffers that its next run overwrites
        # (AOTInductor's stack-allocated outputs: no allocation per call); ``holder`` is a weak
        # reference to the caller whose outputs (a carried state) live there now
        self.static = False
        self.holder: weakref.ReferenceType | None = None


def compiled(
    module: torch.nn.Module,
    example: tuple[object, ...],
    batched: Sequence[bool],
    key: str,
    label: str = "control period",
    batch_last: bool = False,
    static: bool = False,
) -> FlatRunner:
    """Load (or first compile) ``module`` for arguments like ``example`` (tensors or pytrees of
    tensors); every leaf of a ``batched`` argument has the (dynamic) batch size as its first axis.
    ``batch_last``: compile the batch-last rewrite (:mod:`quadnn.compiled.batchlast`) where it applies;
    the runner's batched leaves are then ``(*r, B)`` (part of what ``key`` must distinguish).
    ``static``: the artifact takes exactly the example's shapes (:data:`STATIC_CONFIGS`; also
    part of what ``key`` must distinguish).
    """
    if key in _LOADED:
        runner = _LOADED[key]
        runner.build_seconds = 0.0
        return runner
    leaves, in_spec = tree.flatten(tuple(example))
    flags = [b for arg, b in zip(example, batched, strict=True) for _ in tree.flatten(arg)[0]]
    flat = _Flat(module, in_spec)
    with torch.no_grad():
        flat(*leaves)  # one eager call: the output structure
    assert flat.out_spec is not None
    path = cache_dir() / f"{label.replace(' ', '_')}-{key}.pt2"
    layout_file = path.with_suffix(".layout")  # which leaves the artifact takes and gives batch-last
    t0 = time.perf_counter()
    with locked(path.parent / f".{path.stem}.lock"):
        # only what a quadnn process built and recorded is loaded: the artifact and its sidecar
        built = not (cache.verified(path) and cache.verified(layout_file))
        if built:
            if path.exists():
                print(f"quadnn: {path} or its layout has no matching build record: not loading it, rebuilding",
                      file=sys.stderr)  # fmt: skip
            out_last = _compile(flat, tuple(leaves), flags, path, label, batch_last, static)
            in_last = list(flags) if out_last is not None else [False] * len(flags)
            _write_private(layout_file, json.dumps({"in_last": in_last, "out_last": out_last or []}))
            cache.record(layout_file)
            cache.record(path)
        layout = json.loads(cache.read_trusted(layout_file))
        with cache.trusted(path) as verified_path:  # the loader reads the bytes that were checked
            runner = FlatRunner(_load(verified_path), in_spec, flat.out_spec, layout["in_last"], layout["out_last"])
            runner.sha256 = verified_path.sha256  # hashed once, by the check
        runner.path, runner.static = path, static
    runner.build_seconds = time.perf_counter() - t0 if built else 0.0
    _LOADED[key] = runner
    return runner


def _write_private(path: Path, text: str) -> None:
    """Write ``path`` atomically with mode 0600, never through a symlink planted at its name."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_NOFOLLOW, 0o600)
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def _export_batch_last(
    ep: torch.export.ExportedProgram, example: tuple, batched: Sequence[bool], B: object
) -> tuple[torch.export.ExportedProgram, list[bool]] | None:
    """``ep`` rewritten batch-last (:mod:`quadnn.compiled.batchlast`) and exported again, with which of its
    outputs are batch-last; ``None`` if the rewrite does not cover one of its ops (the batch-first
    graph is compiled then)."""
    try:
        module = batchlast.batch_last(ep, batched)
        leaves = tuple(batchlast.to_last(t) if b else t for t, b in zip(example, batched, strict=True))
        shapes = (tuple({t.dim() - 1: B} if b else None for t, b in zip(leaves, batched, strict=True)),)
        return torch.export.export(module, leaves, dynamic_shapes=shapes, strict=False), module.out_batched
    except batchlast.UnsupportedError as exc:
        print(f"quadnn: compiling batch-first ({exc})", file=sys.stderr)
        return None


@contextlib.contextmanager
def _stack_allocating_wrapper() -> Iterator[None]:
    """Inductor's C++ wrapper that can stack-allocate, for the builds inside this block.

    Inductor picks the CPU wrapper class once per process, from the configuration the first build
    ran under (``torch._inductor.codegen.common.init_backend_registration``), so a static build
    after a dynamic one would silently get the heap-allocating wrapper. Here the class is chosen
    per build: registered first under the default configuration, swapped in for this block only.
    """
    from torch._inductor.codegen import common
    from torch._inductor.codegen.cpp_wrapper_cpu_array_ref import CppWrapperCpuArrayRef

    common.init_backend_registration()
    before = common.device_codegens["cpu"]
    common.device_codegens["cpu"] = dataclasses.replace(before, cpp_wrapper_codegen=CppWrapperCpuArrayRef)
    try:
        yield
    finally:
        common.device_codegens["cpu"] = before


@contextlib.contextmanager
def _deep_recursion(limit: int = 20_000) -> Iterator[None]:
    """Python's recursion limit raised while Inductor generates code: it prints each index
    expression recursively (sympy), and the batch-last EKF period's nest ~170 deep, about 1,000
    frames, past the default limit (a RecursionError, 2026-12-23). Python 3.11+ frames of pure
    Python calls do not grow the C stack, so the higher limit is safe."""
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, limit))
    try:
        yield
    finally:
        sys.setrecursionlimit(old)


def _compile(
    module: torch.nn.Module,
    example: tuple,
    batched: Sequence[bool],
    path: Path,
    label: str,
    batch_last: bool = False,
    static: bool = False,
) -> list[bool] | None:
    """Export and compile ``module`` to ``path``; for a batch-last artifact, which outputs are
    batch-last (``None``: batch-first). ``static``: for the example's shapes only."""
    from torch._inductor import aoti_compile_and_package

    # how long: 20-60 s for one vehicle, 1-5 min for a batch with an estimator (docs/choices.md, "The test loop")
    print(f"quadnn: compiling the {label} for this machine (once; 20 s to a few minutes) -> {path}", file=sys.stderr)
    t0 = time.perf_counter()
    B = torch.export.Dim("batch", min=1, max=1 << 20)
    shapes = None if static else (tuple({0: B} if b else None for b in batched),)  # one spec for ``*args``
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp.pt2")
    try:
        with torch.no_grad(), warnings.catch_warnings():
            warnings.simplefilter("ignore", FutureWarning)  # torch-internal deprecations, not ours
            warnings.simplefilter("ignore", DeprecationWarning)
            ep = torch.export.export(module, tuple(example), dynamic_shapes=shapes, strict=False)
            last = _export_batch_last(ep, example, batched, B) if batch_last and not static else None
            program = last[0] if last else ep
            configs = {**INDUCTOR_CONFIGS, **(BATCH_LAST_CONFIGS if last else {}), **(STATIC_CONFIGS if static else {})}
            if _branches(program):  # one vehicle: both ways, selected (the stack-allocating wrapper)
                if static:
                    program = torch.export.export(_BothWays(program), tuple(example), strict=False)
                else:
                    configs |= BRANCH_CONFIGS
            with _stack_allocating_wrapper() if static else contextlib.nullcontext(), _deep_recursion():
                aoti_compile_and_package(program, package_path=str(tmp), inductor_configs=configs)
    except Exception as exc:
        tmp.unlink(missing_ok=True)
        raise RuntimeError(
            f"compiling the {label} failed ({type(exc).__name__}: {' '.join(str(exc).split())[:400]}); "
            "sim.backend=eager runs the same law without compiling"
        ) from exc
    os.replace(tmp, path)  # atomic: a reader never sees half an artifact
    print(f"quadnn: compiled in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return last[1] if last else None


def _branches(program: torch.export.ExportedProgram) -> bool:
    """Whether ``program``'s graph holds a ``torch.cond``."""
    return any(n.target is torch.ops.higher_order.cond for n in program.graph.nodes)


class _BothBranches(torch.fx.Interpreter):
    """Runs a graph with each ``torch.cond`` evaluated both ways, its outputs selected by the predicate."""

    def call_function(self, target: Any, args: Any, kwargs: dict) -> Any:
        if target is torch.ops.higher_order.cond:
            pred, true_gm, false_gm, operands = args
            both = zip(true_gm(*operands), false_gm(*operands), strict=True)
            return tuple(torch.where(pred, a, b) for a, b in both)
        return super().call_function(target, args, kwargs)


class _BothWays(torch.nn.Module):
    """``program`` without branches, for the one-vehicle (static) build: Inductor's stack-allocating
    wrapper cannot hold a branch's outputs in torch 2.13 (its array tensors are assigned to heap
    handles: the wrapper does not compile, 2026-12-25). The same values bit for bit, where selecting
    (a branch taken only when it changes something, like the EKF's update, costs its work every call)."""

    def __init__(self, program: torch.export.ExportedProgram) -> None:
        super().__init__()
        self.gm = program.module()

    def forward(self, *leaves: Tensor) -> Any:
        return _BothBranches(self.gm).run(*leaves)


def _load(path: str) -> Callable:
    """The artifact's runner, called with flat tensors, returning a list of tensors.

    Straight to the C++ loader: ``torch._inductor.aoti_load_package`` would first import
    Inductor and Dynamo (~2.5 s per process) and its wrapper re-parses pytree specs on every
    call (~100 us); both are needless for flat inputs. Falls back to the public loader.
    """
    try:
        loader = torch._C._aoti.AOTIModelPackageLoader(path, "model", False, 1, -1)

        def runner(*args: torch.Tensor) -> list[torch.Tensor]:
            return loader.boxed_run(list(args))

        return runner
    except (AttributeError, TypeError, RuntimeError):
        package = torch._inductor.aoti_load_package(path)
        return lambda *args: package(*args)
