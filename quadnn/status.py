"""The status of a run (one vehicle, one sweep job), as written in every results table."""

from __future__ import annotations

from enum import StrEnum


class Status(StrEnum):
    """``ok`` flew to the end; ``diverged`` left the envelope (kept with its log and reason);
    ``failed`` a config or code error; ``corrupt`` a job whose files cannot be read; ``missing``
    a job of the grid that left no summary."""

    OK = "ok"
    DIVERGED = "diverged"
    FAILED = "failed"
    CORRUPT = "corrupt"
    MISSING = "missing"
