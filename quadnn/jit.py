"""TorchScript for the per-step maths, with an eager escape hatch."""

from __future__ import annotations

import os
import warnings

import torch


def script(fn):
    """``torch.jit.script(fn)`` unless ``QUADNN_NO_SCRIPT=1`` (then ``fn`` runs eagerly).

    TorchScript runs the per-step maths with about half the CPU dispatch cost of eager mode for
    the small tensors of a control step and gives identical results (tests/test_geometric.py compares both). It is
    marked deprecated in favour of ``torch.compile``, whose start-up compile takes tens of seconds
    per run here; the warning is silenced on purpose.
    """
    if os.environ.get("QUADNN_NO_SCRIPT"):
        return fn
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        return torch.jit.script(fn)
