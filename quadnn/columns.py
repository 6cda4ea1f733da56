"""What each column of quadnn's tables means: its unit and, where the name does not say it, what it covers.

:func:`unit` and :func:`description` answer by column name for the time series (plant variables,
the control period's columns, the reference), the summary rows (metrics, timing, identity) and
the flattened config (``vehicle.m``, ``sim.rate``, ...). :func:`write_atomic`
stores both as Parquet field metadata (``unit``, ``description``), so any Parquet reader sees them;
:func:`units` reads them back. Units are FMI unit names ("1": dimensionless).
"""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from quadnn._layout_names import UNITS as PLANT_UNITS

#: column-name prefix -> unit, longest prefix first (period columns, reference, weights)
_PREFIX = [
    ("dDelta1_bar_", "N/s"), ("Delta1_bar_", "N"), ("Delta2_bar_", "N.m"), ("dOmega_c_", "rad/s2"),
    ("Omega_c_", "rad/s"), ("eOmega_", "rad/s"), ("Rc_", "1"), ("ex_", "m"), ("ev_", "m/s"), ("eR_", "1"),
    ("xd_", "m"), ("vd_", "m/s"), ("norm_", "1"), ("final_norm_", "1"), ("us_per_step_", "us"),
]  # fmt: skip
_EXACT = {
    "t": "s", "Psi": "1", "f": "N", "saturated": "1", "yaw_given_up": "N.m",
    "rmse_ex": "m", "mean_ex": "m", "max_ex": "m", "rmse_eR": "1", "max_eR": "1", "rmse_ex_all": "m",
    "saturation_share": "1", "est_rmse_x": "m", "est_rmse_R": "1", "est_nees_mean": "1",
    "t_end": "s", "real_time_factor": "1", "build_time": "s", "wall_time": "s",
    "sim.duration": "s", "sim.rate": "Hz", "sim.dt_internal": "s", "sim.transient": "s",
    "sim.max_position_error": "m", "sim.x0_offset": "m", "sim.max_log_gb": "GB",
    "wind.speed": "m/s", "wind.direction": "deg", "wind.altitude": "m", "wind.gust.amplitude": "m/s",
    "wind.gust.start": "s", "wind.gust.duration": "s",
    "controller.gains.kx_per_kg": "1/s2", "controller.gains.kv_per_kg": "1/s", "controller.gains.kR": "N.m/rad",
    "controller.gains.kOmega": "N.m.s/rad", "vehicle.J": "kg.m2", "vehicle.omega_min": "rad/s",
    "vehicle.omega_max": "rad/s",
}  # fmt: skip
_DESCRIPTIONS = {
    "fmu_identity": "what the FMU flown is: build:fmi<2|3>:<digest of sources, flags, compiler>, or file:<sha256>",
    "inputs_digest": "digest of the plug-in sources and data files in the job's identity",
    "outputs": "the files the job wrote, as verified on resume and by quadnn-collect",
    "rmse_ex": "RMS of the position error |x - x_d| over t >= sim.transient (the transient excluded)",
    "mean_ex": "mean position error |x - x_d| over t >= sim.transient (the metric of Neural-Fly's flights)",
    "max_ex": "largest position error |x - x_d| over t >= sim.transient",
    "rmse_eR": "RMS of the attitude error |e_R| over t >= sim.transient",
    "max_eR": "largest attitude error |e_R| over t >= sim.transient",
    "rmse_ex_all": "RMS of the position error over the whole flight, transient included",
    "est_rmse_x": "RMS of the estimator's position error over the logged rows at t >= sim.transient (NaN: "
    "no sensing or no time series)",
    "est_rmse_R": "RMS of the estimator's attitude error (rotation vector) over the logged rows at t >= sim.transient",
    "est_nees_mean": "mean NEES of the estimate over the logged rows at t >= sim.transient (9 if consistent; "
    "NaN: no covariance)",
    "saturation_share": "fraction of the control periods flown (whole flight) with a rotor at its speed limit",
    "t_end": "time the vehicle stopped (sim.duration unless it diverged or failed)",
    "real_time_factor": "simulated time / wall time of the flight loop (one-off builds excluded)",
    "build_time": "one-off compile time of the control period (0 when loaded from the cache)",
    "wall_time": "wall time of the flight, one-off builds excluded",
    "sweep": "the sweep's id: its directory name (a single run: its output directory's name)",
    "job": "the job's number in its sweep (Hydra's job.num; -1: a grid job that never started)",
    "swept_keys": "the config keys the sweep varies",
    "vehicle": "index of the vehicle in its batch",
    "events": "the config's timed plant changes (quadnn.events), one JSON object each",
    "events_applied": "the events as they took effect: period start times (s) and the values set, JSON",
}


def unit(column: str) -> str | None:
    """The unit of a table column by its name, or None when it has none (ids, names, flags)."""
    if column in _EXACT:
        return _EXACT[column]
    if column.startswith("vehicle."):
        return PLANT_UNITS.get(column[len("vehicle.") :])
    if column.startswith("plant_"):  # a tunable parameter in force per row (timed events)
        return PLANT_UNITS.get(column[len("plant_") :])
    if column in PLANT_UNITS and PLANT_UNITS[column]:
        return PLANT_UNITS[column]
    for prefix, u in _PREFIX:
        if column.startswith(prefix):
            return u
    return None


def description(column: str) -> str | None:
    """What a column covers where its name does not say it (e.g. metrics after the transient)."""
    if column.startswith("plant_"):
        return f"the plant's {column[len('plant_') :]} in force over the period starting at t (timed events)"
    return _DESCRIPTIONS.get(column)


def write_atomic(df: pd.DataFrame, path: Path) -> Path:
    """Write ``df`` to ``path`` (Parquet) through a temporary name and a rename: readers see the old
    file or the new one, never half of one. Each field carries its unit and description as Parquet
    field metadata (read back with :func:`units`)."""

    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        table = pa.Table.from_pandas(df, preserve_index=False)
        fields = []
        for f in table.schema:
            meta = {k: v for k, v in (("unit", unit(f.name)), ("description", description(f.name)))
                    if v}  # fmt: skip
            fields.append(f.with_metadata(meta) if meta else f)
        pq.write_table(table.cast(pa.schema(fields, metadata=table.schema.metadata)), tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def units(path: str | Path) -> dict[str, str]:
    """Column -> unit of a table quadnn wrote (from its Parquet field metadata); columns without
    a unit (ids, names, statuses) are absent."""

    schema = pq.read_schema(path)
    return {f.name: f.metadata[b"unit"].decode() for f in schema if f.metadata and b"unit" in f.metadata}
