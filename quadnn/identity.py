"""What a result is a result of: a job's identity, from its configuration, code and artifacts.

``job_id`` hashes the fully resolved configuration, the digest of the code (every source of the
installed ``quadnn`` package and of the FMU it builds), what the FMU is a build of (sources, flags
and compiler; a given FMU file by its content), the content of every plug-in and of the user
modules it depends on (:mod:`quadnn.plugins`), the content of every data file the run read
(:mod:`quadnn.datafiles`), and what the compiled graph depends on beyond the code (torch
version, CPU vector ISA).
A resumed sweep skips a job only when a complete summary carries the same ``job_id``
(:func:`quadnn.apps.fly.main`); anything else reruns it.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import torch

from quadnn.cache import sha256
from quadnn.fmu import build
from quadnn.plant import package_fmu_target
from quadnn.plugins import digests

if TYPE_CHECKING:
    from quadnn.config import PlantSpec, Run

PACKAGE = Path(__file__).resolve().parent


@functools.cache
def code_digest() -> str:
    """SHA-256 of the package's sources (``quadnn/**/*.py``, the native loop's and the FMU's C
    sources), 16 hex digits."""
    h = hashlib.sha256()
    files = sorted(PACKAGE.rglob("*.py")) + sorted((PACKAGE / "compiled" / "csrc").glob("*.c"))
    try:
        files += [*build.SOURCES, build.HERE / "modelDescription.xml"]
    except ImportError:  # pragma: no cover - a package without its FMU sources
        pass
    for f in files:
        h.update(str(f.name).encode() + b"\0" + f.read_bytes())
    return h.hexdigest()[:16]


_FILE_DIGESTS: dict[tuple[str, int, int], str] = {}


def file_digest(path: str | os.PathLike) -> str:
    """:func:`quadnn.cache.sha256` of a file, memoised per path, size and mtime."""

    st = os.stat(path)
    key = (str(Path(path).resolve()), st.st_size, st.st_mtime_ns)
    if key not in _FILE_DIGESTS:
        _FILE_DIGESTS[key] = sha256(Path(path))
    return _FILE_DIGESTS[key]


def fmu_identity(plant: PlantSpec) -> str:
    """What the flown FMU is a build of: for the package's FMU (the file built in the cache), its
    sources, compiler flags and compiler (:func:`quadnn.fmu.build.build_digest`), not the archive's
    bytes, so a rebuilt FMU (another cache, another node) is the same input; for any other FMU file
    (``plant.fmu``, ``$QUADNN_FMU``), the file's SHA-256."""

    path = Path(plant.path())
    if path == package_fmu_target(plant.fmi):
        return f"build:fmi{plant.fmi}:{build.build_digest()}"
    return f"file:{file_digest(path)}"


def job_identity(config: dict[str, Any], run: Run) -> dict[str, str]:
    """``job_id`` and its parts for a resolved config (a plain dict) and the :class:`Run` built from it.

    The parts: the config; the package's code digest; the FMU (:func:`fmu_identity`); the content
    of every plug-in and its out-of-environment dependencies (:func:`quadnn.plugins.digests`); the
    content of every data file the run read (``run.wind.data_files()``, :mod:`quadnn.datafiles`);
    torch's version and the CPU's vector ISA (what a compiled graph depends on).
    """

    code, fmu_id = code_digest(), fmu_identity(run.plant)
    parts = {
        "config": config,
        "code_digest": code,
        "fmu": fmu_id,
        "plugins": digests(run.cfg.plugins),
        "data_files": run.wind.data_files(),
        "torch": torch.__version__,
        "isa": str(torch.backends.cpu.get_cpu_capability()),
    }
    blob = json.dumps(parts, sort_keys=True, default=str).encode()
    return {
        "job_id": hashlib.sha256(blob).hexdigest()[:20],
        "code_digest": code,
        "fmu_identity": fmu_id,
        "inputs_digest": hashlib.sha256(
            json.dumps([parts["plugins"], parts["data_files"]], sort_keys=True).encode()
        ).hexdigest()[:16],
    }
