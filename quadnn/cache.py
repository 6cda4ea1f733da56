"""The per-user cache: the built FMU and the compiled control periods.

``$QUADNN_CACHE`` if set, else the platform's user cache directory (``~/.cache/quadnn`` on
Linux, via ``platformdirs``). Nothing is written into the package or the checkout, so an
installed (non-editable) quadnn works from any directory.
"""

from __future__ import annotations

import os
from pathlib import Path

import platformdirs


def cache_root() -> Path:
    """The cache directory (created on first use by whoever writes into it)."""
    return Path(os.environ.get("QUADNN_CACHE") or platformdirs.user_cache_dir("quadnn"))
