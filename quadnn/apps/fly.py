"""One flight from the composed config; ``-m`` runs a grid on Hydra's launchers.

    quadnn-fly                                   # defaults of conf/config.yaml (or python experiments/fly.py)
    quadnn-fly controller=geometric wind=gusty
    quadnn-fly -m experiment=paper_wind          # 40 jobs, joblib, 2 at a time
    quadnn-fly -m experiment=smoke hydra/launcher=submitit_local
    quadnn-fly -m experiment=smoke hydra/launcher=slurm hydra.launcher.partition=cpu

Each job writes ``timeseries.parquet``, ``summary.parquet`` and ``figures/`` in its Hydra output
directory. A job whose summary exists (and did not fail) is skipped, so re-running an interrupted
sweep's command runs only the rest. The sweep is collected into ``results.parquet`` at the end.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # idle BLAS threads spin and steal the cores

import logging
import sys
import time
from pathlib import Path

import hydra
import pandas as pd
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

from quadnn import config as qconfig
from quadnn.conf import CONF_DIR
from quadnn.params import ConfigError
from quadnn.status import Status

log = logging.getLogger("quadnn")


def main(cfg: DictConfig) -> float:
    """The Hydra task function: one job (in the launcher's worker process for ``-m``)."""
    import torch

    from quadnn.results import run_flight

    hc = HydraConfig.get()
    multirun = hc.mode == RunMode.MULTIRUN
    torch.set_num_threads(1)  # one thread per job: parallel jobs share the cores
    out = Path(hc.runtime.output_dir)
    done = out / "summary.parquet"
    if done.exists():
        prev = pd.read_parquet(done)
        if prev["status"].iloc[0] != Status.FAILED:
            log.info(
                "job %s: summary exists (%s), skipping",
                hc.job.num if multirun else out,
                prev["status"].iloc[0],
            )
            return float(prev["rmse_ex"].iloc[0])
    t0 = time.perf_counter()
    choices = {k: str(v) for k, v in hc.runtime.choices.items() if not k.startswith("hydra")}
    try:
        row = run_flight(cfg, out, progress=not multirun, overrides=list(hc.overrides.task), choices=choices)
    except ConfigError as exc:
        log.error("invalid configuration: %s", exc)
        if multirun:  # keep the job in the results with its reason
            from quadnn.results import summary_row

            summary_row(
                cfg, Status.FAILED, f"ConfigError: {exc}", {}, 0.0, list(hc.overrides.task), choices
            ).to_parquet(done, index=False)
            return float("inf")
        raise SystemExit(2) from None
    r = row.iloc[0]
    log.info(
        "job %s finished in %.1f s: %s%s rmse_ex=%.4g m max_ex=%.4g m",
        hc.job.num if multirun else "",
        time.perf_counter() - t0,
        r["status"],
        f" ({r['reason']})" if r["reason"] else "",
        r["rmse_ex"],
        r["max_ex"],
    )
    if not multirun:
        print(
            row[["name", "status", "rmse_ex", "max_ex", "rmse_eR", "saturation_share", "wall_time"]].to_string(
                index=False
            )
        )
        print(f"results in {out}")
    if not multirun and r["status"] == Status.FAILED:
        raise SystemExit(1)  # a failed single run exits non-zero (its summary is written)
    return float(r["rmse_ex"]) if r["status"] == Status.OK else float("inf")


def _with_sweep_dir(argv: list[str]) -> list[str]:
    """Give a multirun a resumable, collision-free directory unless the user set one."""
    if not any(a in ("-m", "--multirun") for a in argv) or any(a.startswith("hydra.sweep.dir=") for a in argv):
        return argv
    from quadnn.sweep import sweep_dir_for

    overrides = [a for a in argv[1:] if not a.startswith("-")]
    return [*argv, f"hydra.sweep.dir={sweep_dir_for(overrides)}"]


def cli() -> None:
    """The ``quadnn-fly`` console script: the Hydra app over the package's ``conf/``."""
    qconfig.register()
    sys.argv = _with_sweep_dir(sys.argv)
    hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")(main)()


if __name__ == "__main__":
    cli()
