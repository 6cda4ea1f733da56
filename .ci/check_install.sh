#!/usr/bin/env bash
# The package as a user installs it: non-editable, pinned, into a fresh venv, used from a
# directory outside the checkout (console scripts, package configs, FMU built into the cache).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
PYTHON="${PYTHON:-$(command -v python3.11 || command -v python3.12 || command -v python3.13 || command -v python3)}"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
"$PYTHON" -m venv "$WORK/venv"
"$WORK/venv/bin/pip" install --quiet -c "$ROOT/constraints.txt" "$ROOT"
export QUADNN_CACHE="$WORK/cache"
cd "$WORK"
BIN="$WORK/venv/bin"
"$BIN/python" -c 'import quadnn, sys; assert "site-packages" in quadnn.__file__, quadnn.__file__'
"$BIN/quadnn-fly" experiment=smoke figures=false hydra.run.dir=run | tail -3
test -f run/summary.parquet
"$BIN/quadnn-fly" -m experiment=smoke sim.seed=0,1 hydra.sweep.dir=sweep | tail -2
"$BIN/quadnn-collect" sweep | tail -2
"$BIN/quadnn-paper" --quiet --out paper sim.duration=2 sim.transient=1 | tail -4
test -f paper/summary.parquet && test -f paper/figures/comparison.png
ls "$QUADNN_CACHE"/fmu/*/QuadrotorWind.fmu >/dev/null
"$BIN/python" -c 'import quadnn.sensors, quadnn.estimators, quadnn.sensing, quadnn.events, quadnn.controllers.model'
# the sensing presets come from the package's conf (sensors/, estimator/, sensing/ groups)
"$BIN/quadnn-fly" sensing=outdoor sim.duration=0.5 sim.transient=0 figures=false hydra.run.dir=sensing | tail -1
"$BIN/quadnn-fly" vehicle=paper_motors 'events=[{t: 0.5, set: {eta_3: 0.7}}]' sim.duration=1 sim.transient=0 \
    figures=false hydra.run.dir=events | tail -1
# a wind field over the airframe (conf/wind/front.yaml, its front at the vehicle within the flight)
"$BIN/quadnn-fly" experiment=gust_front wind.extra.0.start=0.2 sim.duration=0.5 sim.transient=0 \
    figures=false hydra.run.dir=field | tail -1
# the Neural-Fly preset (conf/tunnel/, conf/vehicle/neural_fly.yaml) and the bisection sweeper from the package
"$BIN/quadnn-fly" experiment=neural_fly tunnel=v8_5_sin sim.backend=eager sim.duration=0.5 sim.transient=0 \
    hydra.run.dir=neural_fly | tail -1
"$BIN/quadnn-fly" -m hydra/sweeper=bisect hydra/launcher=basic trajectory=hover sim.duration=0.3 sim.transient=0.1 \
    hydra.sweeper.seeds=1 hydra.sweeper.iterations=0 hydra.sweeper.limit=1 hydra.sweep.dir=bisect | tail -1
test -f bisect/margins.parquet
"$BIN/python" -m quadnn.ssp --out plant.ssp && test -s plant.ssp  # the presets composed from the package's conf
echo "installed package: console scripts OK outside the checkout"
