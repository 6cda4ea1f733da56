"""``hydra/sweeper=bisect``: the largest value of one config key at which a flight still passes,
found by bisection, one Hydra job per flight, on whatever launcher the config names.

A margin search (issue 29): for each cell of the grid ``params`` (e.g. ``variant: a,b,c``; command-
line sweeps add axes), the largest ``key`` in ``[low, high]`` at which every seed ``0 .. seeds-1``
flies ``ok`` with ``metric <= limit`` (absolute) or ``metric <= factor x`` the same seed's metric
in the ``baseline`` flight (the cell with the ``baseline`` overrides, e.g. ``[sensing=ideal]``).
The predicate is taken to be monotone (passes below the margin, fails above). Round by round,
every cell's next trial is launched in one batch: the two ends first, then ``iterations``
halvings of the bracket (the midpoint; the geometric mean when ``scale: log``; with ``step > 0``
the values are multiples of ``step`` and the search ends when the bracket is one step).

Each job is a normal quadnn job in ``<sweep dir>/<job number>``, so re-running the same command
resumes: the same trials come in the same order, and complete jobs of the same identity are
skipped. Writes ``<sweep dir>/search.parquet`` (one row per trial) and ``margins.parquet`` (per
cell: ``margin`` the largest passing value, ``fails_at`` the smallest failing one; NaN where the
search did not find one), and logs the table.
"""

from __future__ import annotations

import itertools
import logging
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd
from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.config_store import ConfigStore
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.plugins import Plugins
from hydra.plugins.sweeper import Sweeper
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig

from quadnn.columns import write_atomic

log = logging.getLogger("quadnn")


@dataclass
class BisectSweeperConf:
    _target_: str = "hydra_plugins.quadnn_bisect.BisectSweeper"  # the name it is registered under
    key: str = "sim.compute_delay"  # the config key searched
    low: float = 0.0
    high: float = 0.1
    scale: str = "linear"  # linear | log (low > 0)
    step: float = 0.0  # > 0: values are multiples of step (e.g. the plant step for a delay)
    iterations: int = 6  # halvings of the bracket after its two ends
    seeds: int = 5  # each trial flies sim.seed = 0 .. seeds - 1
    metric: str = "rmse_ex"  # a column of the job's summary
    limit: float | None = None  # absolute: pass if metric <= limit
    factor: float = 2.0  # otherwise: pass if metric <= factor x the baseline's, seed by seed
    baseline: list[str] = field(default_factory=list)  # overrides of the baseline flights
    params: dict[str, str] = field(default_factory=dict)  # the grid: one search per cell


def register() -> None:
    """``hydra/sweeper=bisect``: the config in Hydra's store and the class among its plugins
    (:func:`quadnn.config.register` calls it, before any Hydra app composes). Hydra accepts plugins
    only under the ``hydra_plugins`` namespace, which it scans; an editable install of the
    checkout does not put a package there on the import path, so this module stands in for
    ``hydra_plugins.quadnn_bisect`` (in ``sys.modules``, and as the class's ``__module__``) and the
    class is registered by hand."""
    ConfigStore.instance().store(group="hydra/sweeper", name="bisect", node=BisectSweeperConf, provider="quadnn")
    Plugins.instance().register(BisectSweeper)


def midpoint(lo: float, hi: float, scale: str, step: float) -> float:
    """The next trial inside ``(lo, hi)``: the midpoint, the geometric mean (``log``), on the grid of ``step``."""
    if step > 0:
        return step * math.floor((round(lo / step) + round(hi / step)) / 2)
    return math.sqrt(lo * hi) if scale == "log" else 0.5 * (lo + hi)


def done(lo: float, hi: float, step: float) -> bool:
    """Whether the bracket can be halved no further (one step wide)."""
    return step > 0 and round(hi / step) - round(lo / step) <= 1


def label(cell: list[str], cells: list[list[str]]) -> str:
    """The overrides of ``cell`` that differ between cells (``all`` for a single cell)."""
    varying = [o for o in cell if any(o not in other for other in cells)]
    return " ".join(varying) or "all"


class BisectSweeper(Sweeper):
    def __init__(self, **conf: Any) -> None:
        self.conf = BisectSweeperConf(**{k: v for k, v in conf.items() if k != "_target_"})
        c = self.conf
        if c.scale not in ("linear", "log"):
            raise ValueError(f"hydra.sweeper.scale = {c.scale!r}: allowed ['linear', 'log']")
        if not (c.low < c.high) or (c.scale == "log" and c.low <= 0) or c.seeds < 1 or c.iterations < 0:
            raise ValueError(f"hydra.sweeper: need low < high (low > 0 for log), seeds >= 1, iterations >= 0: {c}")
        self.config: DictConfig | None = None
        self.launcher: Any = None
        self.hydra_context: HydraContext | None = None
        self.job_idx = 0

    def setup(self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig) -> None:
        self.hydra_context, self.config = hydra_context, config
        self.launcher = Plugins.instance().instantiate_launcher(hydra_context=hydra_context,
                                                                task_function=task_function, config=config)  # fmt: skip

    def _cells(self, arguments: list[str]) -> list[list[str]]:
        """Every cell of the grid (``params`` and the command line's sweeps): its overrides."""
        assert self.hydra_context is not None
        text = [f"{k}={v}" for k, v in self.conf.params.items()] + list(arguments)
        parsed = OverridesParser.create(config_loader=self.hydra_context.config_loader).parse_overrides(text)
        return BasicSweeper.split_arguments(parsed, None)[0] if parsed else [[]]

    def _launch(self, jobs: list[list[str]]) -> list[dict[str, Any]]:
        """One batch on the launcher: per job its status and metric (from its summary.parquet)."""
        self.validate_batch_is_legal(jobs)
        returns = self.launcher.launch(jobs, initial_job_idx=self.job_idx)
        self.job_idx += len(jobs)
        out = []
        for r in returns:
            try:
                s = pd.read_parquet(Path(r.hydra_cfg.hydra.runtime.output_dir) / "summary.parquet").iloc[0]
                value = float(s[self.conf.metric])
                out.append({"status": str(s["status"]), "value": value, "reason": str(s["reason"])})
            except Exception as exc:  # noqa: BLE001 - a job that left no summary is a failed trial, kept
                out.append({"status": "failed", "value": math.inf, "reason": f"{type(exc).__name__}: {exc}"[:200]})
        return out

    def _trials(self, cells: list[list[str]], values: dict[int, float], base: dict[tuple[int, int], float],
                records: list[dict[str, Any]]) -> dict[int, bool]:  # fmt: skip
        """Fly ``values[cell]`` for the cells given, every seed, in one batch: which cells pass."""
        c = self.conf
        if not values:
            return {}
        order = [(i, s) for i in values for s in range(c.seeds)]
        res = self._launch([[*cells[i], f"{c.key}={values[i]!r}", f"sim.seed={s}"] for i, s in order])
        passed = {i: True for i in values}
        for (i, s), r in zip(order, res, strict=True):
            bound = c.limit if c.limit is not None else c.factor * base[(i, s)]
            ok = r["status"] == "ok" and r["value"] <= bound
            passed[i] &= ok
            records.append({"cell": label(cells[i], cells), c.key: values[i], "seed": s, "status": r["status"],
                            c.metric: r["value"], "bound": bound, "pass": ok, "reason": r["reason"]})  # fmt: skip
        return passed

    def sweep(self, arguments: list[str]) -> Any:
        assert self.config is not None
        c, cells = self.conf, self._cells(arguments)
        sweep_dir = Path(self.config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        base: dict[tuple[int, int], float] = {}
        if c.limit is None:  # the baseline flights, every cell and seed
            pairs = list(itertools.product(range(len(cells)), range(c.seeds)))
            res = self._launch([[*cells[i], *c.baseline, f"sim.seed={s}"] for i, s in pairs])
            base = {p: (r["value"] if r["status"] == "ok" else math.nan) for p, r in zip(pairs, res, strict=True)}
        records: list[dict[str, Any]] = []
        n, nan = len(cells), math.nan
        lo, hi = dict.fromkeys(range(n), nan), dict.fromkeys(range(n), nan)  # NaN: not yet known
        for i, ok in self._trials(cells, dict.fromkeys(range(n), c.low), base, records).items():
            (lo if ok else hi)[i] = c.low  # failing at low: no margin in the range
        for i, ok in self._trials(cells, {i: c.high for i in lo if lo[i] == c.low}, base, records).items():
            (lo if ok else hi)[i] = c.high  # passing at high: the margin is at least high
        for _ in range(c.iterations):
            todo = {i: midpoint(lo[i], hi[i], c.scale, c.step) for i in range(n)
                    if not (math.isnan(lo[i]) or math.isnan(hi[i]) or done(lo[i], hi[i], c.step))}  # fmt: skip
            if not todo:
                break
            for i, ok in self._trials(cells, todo, base, records).items():
                (lo if ok else hi)[i] = todo[i]
        margins = pd.DataFrame({"cell": [label(x, cells) for x in cells], "key": c.key,
                                "margin": list(lo.values()), "fails_at": list(hi.values())})  # fmt: skip
        write_atomic(pd.DataFrame(records), sweep_dir / "search.parquet")
        write_atomic(margins, sweep_dir / "margins.parquet")
        log.info("margins of %s (%d jobs):\n%s", c.key, self.job_idx, margins.to_string(index=False))
        return margins


# register()'s docstring says why: the class under the plugin namespace's name, importable by it
BisectSweeper.__module__ = "hydra_plugins.quadnn_bisect"
sys.modules.setdefault("hydra_plugins.quadnn_bisect", sys.modules[__name__])
