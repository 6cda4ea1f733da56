"""The per-user cache: the built FMU and the compiled control periods, and the rules for trusting it.

``$QUADNN_CACHE`` if set, else the platform's user cache directory (``~/.cache/quadnn`` on
Linux, via ``platformdirs``). Nothing is written into the package or the checkout, so an
installed (non-editable) quadnn works from any directory.

What the cache holds is native code that quadnn loads into the process, so it runs only what it
built: every file a loader reads (an artifact and each sidecar) is recorded with its SHA-256 (a
``.sha256`` file beside it) by the process that built it, and loaded only through
:func:`trusted`: the file is opened once without following a symlink, checked (a regular file,
the user's own, not writable by group or others; its record the same), hashed from that open
descriptor, and the loader is handed ``/proc/self/fd/N``, the very file that was hashed, so
nothing can be swapped between the check and the load. A file that fails is rebuilt, never
loaded. A cache directory that is not the user's own or is writable by group or others is
refused (:func:`private_dir`), so another user cannot plant an artifact or a record.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import stat
from collections.abc import Iterator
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
    """Record ``path``'s SHA-256 beside it (written atomically, mode 0600); call from the process that
    built it."""
    digest = sha256(path)
    rec = _record_path(path)
    tmp = rec.with_name(f".{rec.name}.{os.getpid()}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_NOFOLLOW, 0o600)
    with os.fdopen(fd, "w") as f:
        f.write(digest + "\n")
    os.replace(tmp, rec)
    return digest


def _open_private(path: Path) -> int | None:
    """``path`` opened read-only without following a symlink, if it is a regular file of the user's
    that group and others cannot write; else None (closed)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | getattr(os, "O_CLOEXEC", 0))
    except OSError:  # missing, or a symlink (ELOOP)
        return None
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode) or st.st_uid != os.getuid() or st.st_mode & 0o022:
        os.close(fd)
        return None
    return fd


def _fd_sha256(fd: int) -> str:
    h = hashlib.sha256()
    os.lseek(fd, 0, os.SEEK_SET)
    while block := os.read(fd, 1 << 20):
        h.update(block)
    os.lseek(fd, 0, os.SEEK_SET)
    return h.hexdigest()


def open_verified(path: Path) -> tuple[int, str] | None:
    """A descriptor of ``path`` and its SHA-256, when the content matches the digest recorded when it
    was built, both files passing the ownership and permission checks, no symlink followed; else None."""
    rec = _open_private(_record_path(path))
    if rec is None:
        return None
    try:
        expected = os.read(rec, 200).decode(errors="replace").strip()
    finally:
        os.close(rec)
    fd = _open_private(path)
    if fd is None:
        return None
    if _fd_sha256(fd) != expected:
        os.close(fd)
        return None
    return fd, expected


def verified(path: Path) -> bool:
    """True if ``path`` passes :func:`open_verified` now (a loader must still use :func:`trusted`)."""
    opened = open_verified(path)
    if opened is None:
        return False
    os.close(opened[0])
    return True


#: descriptors of the libraries ``dlopen``ed through :func:`trusted` (``keep=True``), held for the
#: life of the process: the dynamic loader knows a library by the name it was opened under, so a
#: closed descriptor whose number came back would make ``/proc/self/fd/N`` name another library
_KEPT: list[int] = []


class TrustedPath(str):
    """``/proc/self/fd/N`` of a verified file, with the ``sha256`` it was verified against."""

    sha256: str


@contextlib.contextmanager
def trusted(path: Path, keep: bool = False) -> Iterator[TrustedPath]:
    """``/proc/self/fd/N`` for the verified ``path`` (:func:`open_verified`), open while the block
    runs: load from it, and the loader reads exactly the bytes that were checked. ``keep``: the
    descriptor stays open for the process (for a library handed to ``dlopen``, which stays loaded
    anyway). CacheError if ``path`` does not verify (its builder records it; a caller rebuilds)."""
    opened = open_verified(path)
    if opened is None:
        raise CacheError(f"{path} does not match its build record (or is a symlink, not yours, or writable by others)")
    fd, digest = opened
    out = TrustedPath(f"/proc/self/fd/{fd}")
    out.sha256 = digest
    try:
        yield out
    finally:
        if keep:
            _KEPT.append(fd)
        else:
            os.close(fd)


def read_trusted(path: Path) -> bytes:
    """The content of the verified ``path`` (a sidecar), read from the descriptor that was checked."""
    with trusted(path) as p:
        return Path(p).read_bytes()
