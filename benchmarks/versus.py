"""`make bench` paired against another commit: every benchmark script, old and new in turn, in one sitting.

    python benchmarks/versus.py OLD_REV [--rounds 6] [--out /tmp/versus]

The old code is checked out into a git worktree under ``--out`` and runs from there
(``PYTHONPATH``) with its own FMU, built from its own ``fmu/`` sources, and its own cache; the new
code is this checkout. Both run this checkout's benchmark scripts (shortened: the arguments in
``ARGS``), one warm-up round first (each version compiles its artifacts into its own cache; not
counted), then ``--rounds`` rounds of old, new for every script, so that drift of the machine's
speed falls on both alike. Prints one table: per row, the medians of each version and the ratio
new / old within a round (median, min-max). docs/speed.md quotes it. A row both versions print
is compared; a row only one prints is listed as such. The old code reads this checkout's
``conf/`` (the editable install maps ``quadnn.conf`` here): pair commits whose ``conf/`` agree.
"""

from __future__ import annotations

import argparse
import collections
import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ARGS = {
    "plant_step": ["--steps", "5000", "--repeat", "3", "--batch", "1000"],
    "closed_loop": ["--duration", "5", "--batches", "1000", "--workers", "1", "--backends", "compiled"],
    "motors": ["--repeat", "2", "--duration", "3", "--batches", "1000"],
    "sensing": ["--repeat", "1", "--duration", "3", "--batches", "1000"],
    "wind_field": ["--repeat", "2", "--batches", "1000", "--duration", "1"],
}
LANE_ROWS = r"\s*(one fmi2DoStep per vehicle|lane kernel, \w+|kernel alone \(SoA, no FMI\))\s+([\d.]+)"


def rows_of(bench: str, text: str) -> dict[str, float]:
    """The figures of one script's output by row name (each script's own unit)."""
    rows: dict[str, float] = {}
    for line in text.splitlines():
        p = line.split()
        if bench == "plant_step":
            if len(p) == 6 and p[0].startswith("0.00"):
                rows[f"Plant.step us (dt_internal {p[0]})"] = float(p[3])
                rows[f"C compute us (dt_internal {p[0]})"] = float(p[2])
            if m := re.match(LANE_ROWS, line):
                rows[f"BatchPlant {m.group(1)} us/veh-step"] = float(m.group(2))
        elif bench == "closed_loop":
            if len(p) == 8 and p[1] == "compiled":
                rows[f"{p[0]}, {p[2]} loop, us/step"] = float(p[6])
            if len(p) >= 12 and p[0].isdigit() and p[1].isdigit():
                rows[f"{p[0]} vehicles, us/veh-step"] = float(p[4])
        elif line.startswith("| ") and not line.startswith("| case"):
            c = [x.strip() for x in line.strip("|").split("|")]
            if bench == "motors":
                rows[f"{c[0]}, instant"], rows[f"{c[0]}, lag"] = float(c[1]), float(c[2])
            else:
                rows[f"{c[0]}, {c[1]} vehicles"] = float(c[2])
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old", help="the commit to compare this checkout with")
    ap.add_argument("--rounds", type=int, default=6)
    ap.add_argument("--out", type=Path, default=Path("/tmp/versus"))
    a = ap.parse_args()
    out, py = a.out.resolve(), sys.executable
    wt = out / "old"
    if not wt.exists():
        subprocess.run(
            ["git", "-C", str(ROOT), "worktree", "add", "-f", "--detach", str(wt), a.old],
            check=True,
            capture_output=True,
        )
    fmu = out / "old.fmu"
    if not fmu.exists():
        subprocess.run([py, str(wt / "fmu" / "build.py"), "--out", str(fmu)], check=True, capture_output=True)
    env = {
        "old": {**os.environ, "PYTHONPATH": str(wt), "QUADNN_FMU": str(fmu), "QUADNN_CACHE": str(out / "cache-old")},
        "new": {**os.environ, "QUADNN_CACHE": str(out / "cache-new")},
    }
    got: dict[str, dict[int, dict[str, float]]] = collections.defaultdict(lambda: collections.defaultdict(dict))
    for r in range(a.rounds + 1):
        for bench, args in ARGS.items():
            for ver in ("old", "new"):
                print(f"round {r or 'warm-up'}: {bench} {ver}", file=sys.stderr, flush=True)
                run = subprocess.run([py, str(ROOT / "benchmarks" / f"{bench}.py"), *args], env=env[ver],
                                     capture_output=True, text=True, cwd=ROOT)  # fmt: skip
                if run.returncode != 0:
                    sys.exit(f"{bench} ({ver}) failed:\n{run.stderr[-2000:]}")
                if r > 0:
                    for row, v in rows_of(bench, run.stdout).items():
                        got[f"{bench}: {row}"][r][ver] = v
    print(f"\nnew = this checkout, old = {a.old}; rounds after a warm-up: {a.rounds}\n")
    print("| row | old (median) | new (median) | new / old per round: median (min-max) |")
    print("|---|---|---|---|")
    for row, rounds in got.items():
        pairs = [(v["old"], v["new"]) for v in rounds.values() if "old" in v and "new" in v]
        if not pairs:
            print(f"| {row} | only {'new' if any('new' in v for v in rounds.values()) else 'old'} prints it | | |")
            continue
        ratio = [n / o for o, n in pairs]
        old, new = statistics.median(o for o, _ in pairs), statistics.median(n for _, n in pairs)
        print(f"| {row} | {old:.3g} | {new:.3g} | {statistics.median(ratio):.2f} ({min(ratio):.2f}-{max(ratio):.2f}) |")


if __name__ == "__main__":
    main()
