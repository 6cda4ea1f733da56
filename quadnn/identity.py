"""What a result is a result of: a job's identity, from its configuration, code and artifacts.

``job_id`` hashes the fully resolved configuration, the digest of the code (every source of the
installed ``quadnn`` package and of the FMU it builds), the content hash of the FMU file the run
uses, and what the compiled graph depends on beyond the code (torch version, CPU vector ISA).
A resumed sweep skips a job only when a complete summary carries the same ``job_id``
(:func:`quadnn.apps.fly.main`); anything else reruns it.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from pathlib import Path
from typing import Any

PACKAGE = Path(__file__).resolve().parent


@functools.cache
def code_digest() -> str:
    """SHA-256 of the package's sources (``quadnn/**/*.py``, the native loop's and the FMU's C
    sources), 16 hex digits."""
    h = hashlib.sha256()
    files = sorted(PACKAGE.rglob("*.py")) + sorted((PACKAGE / "csrc").glob("*.c"))
    try:
        from quadnn.fmu import build

        files += [*build.SOURCES, build.HERE / "modelDescription.xml"]
    except ImportError:  # pragma: no cover - a package without its FMU sources
        pass
    for f in files:
        h.update(str(f.name).encode() + b"\0" + f.read_bytes())
    return h.hexdigest()[:16]


_FILE_DIGESTS: dict[tuple[str, int, int], str] = {}


def file_digest(path: str | os.PathLike) -> str:
    """:func:`quadnn.cache.sha256` of a file, memoised per path, size and mtime."""
    from quadnn.cache import sha256

    st = os.stat(path)
    key = (str(Path(path).resolve()), st.st_size, st.st_mtime_ns)
    if key not in _FILE_DIGESTS:
        _FILE_DIGESTS[key] = sha256(Path(path))
    return _FILE_DIGESTS[key]


def job_identity(config: dict[str, Any], fmu: str | os.PathLike) -> dict[str, str]:
    """``job_id`` and its parts for a resolved config (a plain dict) flown on the FMU at ``fmu``."""
    import torch

    code, fmu_hash = code_digest(), file_digest(fmu)
    parts = {
        "config": config,
        "code_digest": code,
        "fmu_sha256": fmu_hash,
        "torch": torch.__version__,
        "isa": str(torch.backends.cpu.get_cpu_capability()),
    }
    blob = json.dumps(parts, sort_keys=True, default=str).encode()
    return {
        "job_id": hashlib.sha256(blob).hexdigest()[:20],
        "code_digest": code,
        "fmu_sha256": fmu_hash,
    }
