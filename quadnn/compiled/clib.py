"""Small C sources of the package (``quadnn/compiled/csrc``) compiled on first use and loaded with ctypes.

Each source is compiled once per source text, flags and machine with the system's gcc (or ``$CC``)
into the per-user cache (``<cache>/native``), recorded and checked like every other artifact there
(:mod:`quadnn.cache`), and loaded from the checked file.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
from pathlib import Path

from quadnn import cache
from quadnn.locking import locked

CSRC = Path(__file__).resolve().parent / "csrc"


class CompileError(RuntimeError):
    """A C source of the package could not be compiled here (the message says why)."""


def load(name: str, cflags: list[str], libs: tuple[str, ...] = ("-lm",)) -> ctypes.CDLL:
    """``csrc/<name>.c`` compiled with ``cflags`` (once per source, flags and machine) and loaded."""
    source = CSRC / f"{name}.c"
    src = source.read_bytes()
    key = hashlib.sha256(src + repr((cflags, libs)).encode() + os.uname().machine.encode()).hexdigest()[:16]
    path = cache.private_dir("native") / f"{name}-{key}.so"
    with locked(path.parent / f".{path.stem}.lock"):
        if not cache.verified(path):
            gcc = shutil.which(os.environ.get("CC", "gcc"))
            if gcc is None:
                raise CompileError(f"compiling {source.name}: gcc not found (set CC)")
            tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp.so")
            try:
                subprocess.run([gcc, *cflags, str(source), "-o", str(tmp), *libs], check=True, capture_output=True)
            except subprocess.CalledProcessError as exc:
                tmp.unlink(missing_ok=True)
                raise CompileError(f"compiling {source.name} failed: {exc.stderr.decode()[-400:]}") from exc
            os.replace(tmp, path)
            cache.record(path)
    with cache.trusted(path, keep=True) as verified_path:  # dlopen reads the file that was checked
        return ctypes.CDLL(verified_path)
