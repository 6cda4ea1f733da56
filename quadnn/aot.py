"""Ahead-of-time compilation of a control period: ``torch.export`` + AOTInductor, cached on disk.

The eager function is the reference; this backend traces exactly that function into one graph,
compiles it to a shared library with the system C++ compiler (gcc, OpenMP) and loads it with
``torch._inductor.aoti_load_package``. One call then replaces the ~400 small kernel launches of
an eager period (benchmarks/closed_loop.py measures both). Gains, masses and the time step are
inputs of the graph, not constants, so one artifact serves a whole gain sweep; what changes the
graph (controller, features, widths, activations, the code itself, torch, the CPU's vector
instruction set) is the cache key. Artifacts live in ``$QUADNN_CACHE`` or ``build/aot/`` of the
checkout; a file lock makes parallel sweep jobs compile each artifact once.
"""

from __future__ import annotations

import hashlib
import inspect
import json
import os
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path

import torch

from quadnn.locking import locked

ROOT = Path(__file__).resolve().parent.parent
_LOADED: dict[str, Callable] = {}


def cache_dir() -> Path:
    """``$QUADNN_CACHE`` if set, else ``build/aot`` next to the package."""
    return Path(os.environ.get("QUADNN_CACHE") or ROOT / "build" / "aot")


def _vec_isa() -> str:
    """The CPU's vector instruction set as torch sees it (``AVX2``, ``AVX512``...): Inductor emits
    code for the build machine's ISA, so a cache shared by a heterogeneous cluster keys on it."""
    import platform

    return f"{platform.machine()}-{torch.backends.cpu.get_cpu_capability()}"


GRAPH_SOURCES = ("aot.py", "period.py", "allocation.py", "so3.py", "jet.py", "controllers", "nn")


def _source_digest(objects: Sequence[object]) -> str:
    """Hash of the quadnn sources a control period is traced from (:data:`GRAPH_SOURCES`) and
    of the source of ``objects`` (the controller class, activations, features: user plug-ins
    may live outside the package)."""
    h = hashlib.sha256()
    pkg = ROOT / "quadnn"
    for name in GRAPH_SOURCES:
        files = [pkg / name] if name.endswith(".py") else sorted((pkg / name).rglob("*.py"))
        for f in files:
            h.update(f.read_bytes())
    for obj in objects:
        target = obj if inspect.isclass(obj) or inspect.isfunction(obj) else type(obj)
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


def compiled(
    module: torch.nn.Module,
    example: tuple[torch.Tensor, ...],
    batched: Sequence[bool],
    key: str,
    label: str = "control period",
) -> Callable:
    """Load (or first compile) ``module`` for inputs like ``example``; the first axis of every
    ``batched`` input is the (dynamic) batch size. Returns a callable with ``module``'s signature
    whose outputs are a list of tensors."""
    if key in _LOADED:
        return _LOADED[key]
    path = cache_dir() / f"{label.replace(' ', '_')}-{key}.pt2"
    with locked(path.parent / f".{path.stem}.lock"):
        if not path.exists():
            _compile(module, example, batched, path, label)
    runner = _load(path)
    _LOADED[key] = runner
    return runner


def _compile(module, example, batched, path: Path, label: str) -> None:
    from torch._inductor import aoti_compile_and_package

    print(f"quadnn: compiling the {label} for this machine (once; about a minute) -> {path}", file=sys.stderr)
    t0 = time.perf_counter()
    B = torch.export.Dim("batch", min=1, max=1 << 20)
    shapes = [{0: B} if b else None for b in batched]
    params = list(inspect.signature(module.forward).parameters.values())
    var = [i for i, q in enumerate(params) if q.kind is inspect.Parameter.VAR_POSITIONAL]
    if var and len(shapes) > var[0]:  # export wants the specs of a non-empty ``*args`` as one tuple
        shapes = (*shapes[: var[0]], tuple(shapes[var[0] :]))
    shapes = tuple(shapes)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp.pt2")
    try:
        with torch.no_grad(), warnings.catch_warnings():
            warnings.simplefilter("ignore", FutureWarning)  # torch-internal deprecations, not ours
            warnings.simplefilter("ignore", DeprecationWarning)
            ep = torch.export.export(module, tuple(example), dynamic_shapes=shapes, strict=False)
            aoti_compile_and_package(ep, package_path=str(tmp))
    except Exception as exc:
        tmp.unlink(missing_ok=True)
        raise RuntimeError(
            f"compiling the {label} failed ({type(exc).__name__}: {' '.join(str(exc).split())[:400]}); "
            "sim.backend=eager runs the same law without compiling"
        ) from exc
    os.replace(tmp, path)  # atomic: a reader never sees half an artifact
    print(f"quadnn: compiled in {time.perf_counter() - t0:.0f} s", file=sys.stderr)


def _load(path: Path) -> Callable:
    """The artifact's runner, called with flat tensors, returning a list of tensors.

    Straight to the C++ loader: ``torch._inductor.aoti_load_package`` would first import
    Inductor and Dynamo (~2.5 s per process) and its wrapper re-parses pytree specs on every
    call (~100 us); both are needless for flat inputs. Falls back to the public loader.
    """
    try:
        loader = torch._C._aoti.AOTIModelPackageLoader(str(path), "model", False, 1, -1)

        def runner(*args: torch.Tensor) -> list[torch.Tensor]:
            return loader.boxed_run(list(args))

        return runner
    except (AttributeError, TypeError, RuntimeError):
        package = torch._inductor.aoti_load_package(str(path))
        return lambda *args: package(*args)
