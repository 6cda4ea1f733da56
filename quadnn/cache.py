"""The per-user cache: the built FMU and the compiled control periods, and the rules for trusting it.

``$QUADNN_CACHE`` if set, else the platform's user cache directory (``~/.cache/quadnn`` on
Linux, via ``platformdirs``). Nothing is written into the package or the checkout, so an
installed (non-editable) quadnn works from any directory.

What the cache holds is native code that quadnn loads into the process, so it runs only what it
built: every artifact is recorded with its SHA-256 (a ``.sha256`` file beside it) by the process
that built it and checked before it is loaded (:func:`verified`); an artifact without a matching
record is rebuilt, never loaded. A cache directory that is not the user's own or is writable by
group or others is refused (:func:`private_dir`), so another user cannot plant an artifact or a
record.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import platformdirs


class CacheError(RuntimeError):
    """The cache cannot be trusted (ownership or permissions); the message says what to do."""


def cache_root() -> Path:
    """The cache directory (created on first use by whoever writes into it)."""
    return Path(os.environ.get("QUADNN_CACHE") or platformdirs.user_cache_dir("quadnn"))


def private_dir(*parts: str) -> Path:
    """``<cache root>/<parts...>``, created with mode 0700; refused unless it and the root are the
    user's own and not writable by group or others."""
    root = cache_root()
    d = root.joinpath(*parts)
    d.mkdir(parents=True, exist_ok=True, mode=0o700)
    for p in (root, d):
        _check_private(p)
    return d


def _check_private(p: Path) -> None:
    st = p.stat()
    if st.st_uid != os.getuid():
        raise CacheError(
            f"cache directory {p} belongs to uid {st.st_uid}, not to you (uid {os.getuid()}): quadnn loads "
            "compiled code from it, so it must be yours; set QUADNN_CACHE to a directory of your own"
        )
    if st.st_mode & 0o022:
        raise CacheError(
            f"cache directory {p} is writable by group or others (mode {oct(st.st_mode & 0o777)}): anyone could "
            f"plant code there; run `chmod go-w {p}` or set QUADNN_CACHE to a private directory"
        )


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _record_path(path: Path) -> Path:
    return path.with_name(path.name + ".sha256")


def record(path: Path) -> str:
    """Record ``path``'s SHA-256 beside it (written atomically); call from the process that built it."""
    digest = sha256(path)
    rec = _record_path(path)
    tmp = rec.with_name(f".{rec.name}.{os.getpid()}.tmp")
    tmp.write_text(digest + "\n")
    os.replace(tmp, rec)
    return digest


def verified(path: Path) -> bool:
    """True if ``path`` exists and matches the SHA-256 recorded when it was built."""
    rec = _record_path(path)
    if not (path.is_file() and rec.is_file()):
        return False
    return rec.read_text().strip() == sha256(path)
