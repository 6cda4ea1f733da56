"""One flight from the composed config; ``-m`` runs a grid on Hydra's launchers.

    quadnn-fly                                   # defaults of conf/config.yaml (or python experiments/fly.py)
    quadnn-fly controller=geometric wind=gusty
    quadnn-fly -m experiment=paper_wind          # 40 jobs, joblib, 2 at a time
    quadnn-fly -m experiment=smoke hydra/launcher=submitit_local
    quadnn-fly -m experiment=smoke hydra/launcher=slurm hydra.launcher.partition=cpu

Each job writes ``timeseries.parquet``, ``summary.parquet`` and ``figures/`` in its Hydra output
directory, each atomically. A job is skipped only when its directory holds a complete summary
with the same identity (resolved config, code, FMU: :mod:`quadnn.identity`), so re-running an
interrupted sweep's command runs only the rest, and a changed config or code reruns what it
changed. The sweep is collected into ``results.parquet`` at the end.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # idle BLAS threads spin and steal the cores

import logging
import sys
import time
from pathlib import Path
from typing import Any

import hydra
import torch
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from quadnn import config as qconfig
from quadnn import outputs, results, stability, sweep
from quadnn.conf import CONF_DIR
from quadnn.identity import job_identity
from quadnn.locking import locked
from quadnn.params import ConfigError
from quadnn.status import Status
from quadnn.sweep import sweep_dir_for

log = logging.getLogger("quadnn")
#: the lock file a job holds in its directory while it decides, flies and writes
LOCK = ".quadnn.lock"


def main(cfg: DictConfig) -> float:
    """The Hydra task function: one job (in the launcher's worker process for ``-m``).

    Builds and validates the run, then skips it only if the output directory holds a complete
    summary of the same identity (:mod:`quadnn.identity`); otherwise flies it and replaces the
    old outputs. Returns the objective (position RMSE; inf unless ``ok``) for sweepers.
    """

    hc = HydraConfig.get()
    multirun = hc.mode == RunMode.MULTIRUN
    torch.set_num_threads(1)  # one thread per job: parallel jobs share the cores
    out = Path(hc.runtime.output_dir)
    job = str(hc.job.num) if multirun else str(out)
    ids = {"sweep": Path(str(hc.sweep.dir)).name, "job": int(hc.job.num)} if multirun else {"sweep": out.name, "job": 0}
    choices = {k: str(v) for k, v in hc.runtime.choices.items() if not k.startswith("hydra")}
    meta: dict[str, Any] = {"overrides": list(hc.overrides.task), "choices": choices, "ids": ids}
    # one process at a time in a job's directory: the same run started twice at once waits, then
    # skips (a complete summary of its identity); two configurations into one directory run in turn
    with locked(out / LOCK):
        return _job(cfg, out, job, multirun, meta)


def _job(cfg: DictConfig, out: Path, job: str, multirun: bool, meta: dict[str, Any]) -> float:
    """:func:`main` in the job's directory ``out``, its lock held: build, skip or fly, record."""
    try:
        run, ident = _prepare(cfg)
    except Exception as exc:  # any error while building a job is that job's failed row
        return _failed(cfg, out, exc, multirun, meta)

    log.info("%s", stability.summary(run))
    prev = _previous(out / "summary.parquet", ident["job_id"])
    if prev is not None:
        log.info("job %s: complete summary of the same identity (%s), skipping", job, prev["status"])
        return float(prev["rmse_ex"]) if prev["status"] == Status.OK else float("inf")
    t0 = time.perf_counter()
    row = results.run_flight(cfg, out, progress=not multirun, run=run, identity=ident, **meta)
    r = row.iloc[0]
    log.info("job %s finished in %.1f s: %s%s rmse_ex=%.4g m max_ex=%.4g m", job,
             time.perf_counter() - t0, r["status"], f" ({r['reason']})" if r["reason"] else "", r["rmse_ex"],
             r["max_ex"])  # fmt: skip
    if not multirun:
        print(
            row[["name", "status", "rmse_ex", "max_ex", "rmse_eR", "saturation_share", "wall_time"]].to_string(
                index=False
            )
        )
        print(f"results in {out}")
        if r["status"] == Status.FAILED:
            raise SystemExit(1)  # a failed single run exits non-zero (its summary is written)
    return float(r["rmse_ex"]) if r["status"] == Status.OK else float("inf")


def _prepare(cfg: DictConfig) -> tuple[qconfig.Run, dict[str, str]]:
    """The validated run and its identity (the FMU it will fly is built here if needed)."""

    run = qconfig.build(cfg)
    return run, job_identity(OmegaConf.to_container(cfg, resolve=True), run)  # type: ignore[arg-type]


def _previous(path: Path, job_id: str) -> dict | None:
    """The summary row at ``path`` if it is complete, readable and of ``job_id``; else None (rerun)."""
    if not path.exists():
        return None
    try:
        prev = outputs.read_summary(path)
    except outputs.CorruptFileError as exc:
        log.warning("%s; rerunning the job", exc)
        return None
    row = prev.iloc[0].to_dict()
    if row.get("job_id") != job_id:
        log.info("%s holds another configuration, code or input (job_id %s != %s): rerunning", path,
                 row.get("job_id"), job_id)  # fmt: skip
        return None
    if row["status"] not in (Status.OK, Status.DIVERGED):
        return None
    bad = outputs.verify_outputs(path.parent, row)
    if bad is not None:
        log.warning("the outputs are not the set the summary lists (%s); rerunning the job", bad)
        return None
    return row


def _failed(cfg: DictConfig, out: Path, exc: Exception, multirun: bool, meta: dict) -> float:
    """Record a job that could not be built: its failed row (multirun), or exit 2 (single run)."""
    what = "invalid configuration" if isinstance(exc, ConfigError) else "the run could not be built"
    log.error("%s: %s", what, exc)
    out.mkdir(parents=True, exist_ok=True)
    outputs.set_aside(out, f"the rerun could not be built ({type(exc).__name__})")  # out of the tables, kept
    row = results.summary_row(cfg, Status.FAILED, f"{type(exc).__name__}: {exc}"[:500], {}, 0.0, **meta)
    results.write_atomic(row, out / "summary.parquet")
    if not multirun:
        raise SystemExit(2) from None
    return float("inf")


def _with_sweep_dir(argv: list[str]) -> list[str]:
    """Give a multirun a resumable, collision-free directory unless the user set one."""
    if not any(a in ("-m", "--multirun") for a in argv) or any(a.startswith("hydra.sweep.dir=") for a in argv):
        return argv

    overrides = [a for a in argv[1:] if not a.startswith("-")]
    return [*argv, f"hydra.sweep.dir={sweep_dir_for(overrides)}"]


def cli() -> None:
    """The ``quadnn-fly`` console script: the Hydra app over the package's ``conf/``.

    A multirun exits 1 when any job is ``failed``, ``corrupt`` or ``missing`` after collection
    (``--allow-failed`` before the overrides: exit 0 all the same); ``diverged`` jobs are results.
    """

    qconfig.register()
    allow_failed = "--allow-failed" in sys.argv
    sys.argv = _with_sweep_dir([a for a in sys.argv if a != "--allow-failed"])
    multirun = any(a in ("-m", "--multirun") for a in sys.argv)
    hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")(main)()
    if multirun and not allow_failed:
        counts = sweep.LAST_COUNTS
        bad = sweep.bad_jobs(counts or {})
        if counts is None or bad:
            what = f"{sum(bad.values())} of {sum(counts.values())} jobs are {bad}" if counts else "collection failed"
            print(f"quadnn-fly: {what}; rerun the same command to retry them (--allow-failed: exit 0 all the same)",
                  file=sys.stderr)  # fmt: skip
            raise SystemExit(1)


if __name__ == "__main__":
    cli()
