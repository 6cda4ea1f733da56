"""Data files a config names (recorded winds, later tabulated fields and logs): read bounded, and hashed.

Every such file is read through :func:`read_bytes`: only a regular file (not a directory, device,
FIFO or socket: ``/dev/zero`` would never end), at most ``limit_mb`` MB (the model's ``max_mb``
argument, default :data:`DEFAULT_LIMIT_MB`), read in 1 MB blocks, never more than the limit plus one
block. It returns the bytes and their SHA-256, and the model that read them reports the digest as
its ``data_files()``, which :mod:`quadnn.identity` puts into the job's identity: a file whose
content changed reruns the jobs that read it, whatever its name or time stamp.
"""

from __future__ import annotations

import hashlib
import math
import os
import stat
from pathlib import Path

DEFAULT_LIMIT_MB = 64.0  # MB; a recorded wind at 1 kHz for an hour is ~10 MB of CSV
_BLOCK = 1 << 20


def check_limit(limit_mb: float, key: str = "max_mb") -> float:
    """A size limit in MB: finite and > 0."""
    number = isinstance(limit_mb, int | float) and not isinstance(limit_mb, bool)
    if not number or not math.isfinite(limit_mb) or limit_mb <= 0:
        raise ValueError(f"{key} = {limit_mb!r}: must be a finite number of MB > 0")
    return float(limit_mb)


def read_bytes(path: str | os.PathLike, limit_mb: float = DEFAULT_LIMIT_MB) -> tuple[bytes, str]:
    """The content of the regular file ``path`` and its SHA-256 hex digest; ValueError when it is not
    a regular file or is larger than ``limit_mb`` MB (the message says how to raise the limit)."""
    limit = int(check_limit(limit_mb) * 1e6)
    p = Path(path)
    try:  # O_NONBLOCK: opening a FIFO does not wait for a writer; the fstat below refuses it anyway
        fd = os.open(p, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise FileNotFoundError(f"{p} does not exist") from None
    except OSError as exc:
        raise ValueError(f"{p}: cannot open it ({exc.strerror})") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise ValueError(f"{p}: not a regular file (a directory, device, FIFO or socket); give a data file")
        if st.st_size > limit:
            raise ValueError(f"{p}: {st.st_size} bytes, more than the limit of {limit_mb:g} MB (raise max_mb)")
        h, chunks, n = hashlib.sha256(), [], 0
        while block := os.read(fd, _BLOCK):
            n += len(block)
            if n > limit:  # grew while being read
                raise ValueError(f"{p}: more than the limit of {limit_mb:g} MB (raise max_mb)")
            h.update(block)
            chunks.append(block)
    finally:
        os.close(fd)
    return b"".join(chunks), h.hexdigest()
