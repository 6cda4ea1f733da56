"""Shared fixtures: the FMU is built once per session (and only if stale)."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest
import torch

sys.path.insert(0, str(Path(__file__).parent))
torch.set_default_dtype(torch.float64)
torch.set_num_threads(1)


@pytest.fixture(scope="session")
def fmu_path() -> Path:
    from quadnn.plant import default_fmu_path

    return default_fmu_path()


@pytest.fixture
def plant(fmu_path):
    from quadnn.plant import Plant

    with Plant(fmu_path) as p:
        yield p


@pytest.fixture(scope="session")
def fmu_binary(fmu_path, tmp_path_factory) -> Path:
    """The FMU's shared library, unpacked, for direct ctypes calls into the physics."""
    import zipfile

    out = tmp_path_factory.mktemp("fmu")
    with zipfile.ZipFile(fmu_path) as zf:
        zf.extractall(out)
    return out / "binaries" / "linux64" / "QuadrotorWind.so"


os.environ.setdefault("MPLBACKEND", "Agg")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """The slow tests first (stable otherwise): on several xdist workers (a file each, --dist
    loadfile) the files with long tests then start early and the short ones fill in at the end,
    instead of a long test starting last on one worker while the others idle (2 cores)."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)
