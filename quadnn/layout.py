"""The plant's variable layout: the one place where FMU variable names become array positions.

The names, their order and units are generated from ``fmu/variables.py`` into
:mod:`quadnn._layout_names` (``python fmu/variables.py``; ``--check`` tests it is current). The
plant wrapper, the control period, the loop, the log columns and the plots take names and
slices from here, never numbers.
"""

from __future__ import annotations

from typing import Any

from quadnn._layout_names import DIAGNOSTICS, INPUTS, STATES, UNITS

#: the plant's outputs: the states, then the diagnostics
OUTPUTS = STATES + DIAGNOSTICS
#: the time derivatives the sensors read (local variables of the FMU, evaluated with the diagnostics):
#: ``der(v)``, the acceleration of the centre of mass, and ``der(Omega)``; read after the outputs
RATES = tuple(f"der({n}_{i})" for n in ("v", "Omega") for i in (1, 2, 3))
#: one row of the plant's output array as the loop reads it: :data:`OUTPUTS`, then :data:`RATES`
READ = OUTPUTS + RATES

__all__ = ["STATES", "DIAGNOSTICS", "OUTPUTS", "RATES", "READ", "INPUTS", "UNITS", "OUT", "IN", "OUTPUT_INDEX",
           "N_STATES", "STATE", "groups", "state_parts", "group", "column", "set_inputs"]  # fmt: skip


def groups(names: tuple[str, ...]) -> dict[str, slice]:
    """Vector name -> slice: ``x_1..x_3`` -> ``"x"``, ``R_11..R_33`` -> ``"R"``; scalars by their name."""
    out: dict[str, slice] = {}
    for i, n in enumerate(names):
        stem, _, idx = n.rpartition("_")
        key = stem if stem and idx.isdigit() else n
        start = out[key].start if key in out else i
        out[key] = slice(start, i + 1)
    return out


#: slices of a row of :data:`READ` and of :data:`INPUTS` by vector name (``a``: der(v), ``dOmega``: der(Omega))
OUT = {**groups(OUTPUTS), "a": slice(len(OUTPUTS), len(OUTPUTS) + 3), "dOmega": slice(len(OUTPUTS) + 3, len(READ))}
IN = groups(INPUTS)
#: position of each output by name
OUTPUT_INDEX = {n: i for i, n in enumerate(READ)}
N_STATES = len(STATES)
STATE = slice(0, N_STATES)  # OUTPUTS starts with the states


def state_parts(y: Any) -> tuple[Any, Any, Any, Any]:
    """``x, v, R, Omega`` from rows of :data:`OUTPUTS` (or of :data:`STATES`), numpy or torch.

    ``y (*b, >= N_STATES) -> (*b, 3), (*b, 3), (*b, 3, 3) (row-major vec(R)), (*b, 3)``.
    """
    R = y[..., OUT["R"]]
    return y[..., OUT["x"]], y[..., OUT["v"]], R.reshape(*R.shape[:-1], 3, 3), y[..., OUT["Omega"]]


def group(y: Any, name: str) -> Any:
    """The columns of vector ``name`` (e.g. ``"Delta1"``, ``"T"``) of rows of :data:`OUTPUTS`."""
    return y[..., OUT[name]]


def column(y: Any, name: str) -> Any:
    """One output column by name, e.g. ``column(out, "R_33")``."""
    return y[..., OUTPUT_INDEX[name]]


def set_inputs(u: Any, omega: Any, vw: Any, dvw: Any = None) -> None:
    """Write rotor speeds ``(*b, 4)``, the centre's wind ``(*b, 3)`` and, for a wind field, the
    hubs' offsets from it ``dvw (*b, 12)`` (rotor-major) into rows of :data:`INPUTS`, in place;
    ``dvw = None`` leaves the offsets as they are (zero unless a field set them)."""
    u[..., IN["omega"]] = omega
    u[..., IN["vw"]] = vw
    if dvw is not None:
        u[..., IN["dvw"]] = dvw
