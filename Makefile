# The two commands of the README:
#   make paper   set up .venv (pinned by constraints.txt) and run the paper's wind-rejection scenario
#   make test    set up .venv and run the generated-file check, ruff, mypy, the docs build and the whole test suite
#                (on every core: pytest-xdist -n auto; --dist loadfile keeps a test file on one worker, so a
#                module fixture (the Slurm cluster) is set up once; xdist 3.8's xdist_group does not group
#                under pytest 9.2, which no longer reads the node id it rewrites)
#   make test-fast   the inner loop (under a minute once set up): ruff, mypy, the suite without the slow tests
#   make test-ray    the Ray launcher's test, in .venv-ray (the [ray] extra, pinned by constraints-ray.txt)
PYTHON ?= $(shell command -v python3.11 || command -v python3.12 || command -v python3.13 || command -v python3)
VENV   := .venv
PY     := $(VENV)/bin/python
EXTRAS ?= test,optuna

.PHONY: paper test test-fast test-ray setup fmu bench bench-vs sweep docs clean

# $(call install,VENV,CONSTRAINTS,SPEC): pip into VENV, pinned by CONSTRAINTS, then its site-packages
# byte-compiled on every core. pip byte-compiles what it installs on one core (43 of the install's
# 70 s on the 2-core machine, 2026-12-25); compileall -j 0 takes ~30 s. The .pyc files are written
# here, not left to the first import: under PYTHONDONTWRITEBYTECODE (set on this project's
# machines) an import never writes them, and every process would compile torch again (~3 s).
# `-x`: not the packages' own test suites (their `tests/` and `test/` folders: 3,157 of the 12,085
# files; no quadnn process imports one (checked), and one that were imported would compile in
# memory, not fail): 31 -> 23 s (2026-12-25, two alternating pairs). `|| true`: like pip, a file
# that does not compile is skipped (torch ships a Python-3.12-only test module), not an install failure.
# pip -qq: errors only (-q still prints setuptools' notice on editable installs, a
# BuildBackendWarning "Editable installation" that is information, not a deprecation, and
# warnings of the machine's pip config)
comma := ,
define install
$(1)/bin/python -m pip install -qq --upgrade pip
$(1)/bin/python -m pip install -qq --no-compile -c $(2) -e '$(3)'
$(1)/bin/python -m compileall -qq -j 0 -x '/tests?/' $$($(1)/bin/python -c 'import sysconfig; print(sysconfig.get_path("purelib"))') || true
endef

$(VENV)/.installed-$(EXTRAS): pyproject.toml constraints.txt
	$(PYTHON) -c 'import sys; assert (3, 11) <= sys.version_info[:2] < (3, 14), "quadnn needs Python 3.11-3.13"'
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(call install,$(VENV),constraints.txt,.[$(EXTRAS)])
	touch $@

setup: $(VENV)/.installed-$(EXTRAS)

fmu: setup
	$(PY) fmu/build.py --out build/QuadrotorWind.fmu
	$(PY) fmu/build.py --fmi3 --out build/QuadrotorWind3.fmu

paper: setup
	$(PY) experiments/paper.py

test: setup
	$(PY) fmu/variables.py --check
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/mypy
	$(VENV)/bin/mkdocs build --strict --quiet
	$(PY) -m pytest -q -n auto --dist loadfile

docs: setup  # the documentation site (docs/, mkdocs.yml) into build/site/, offline, warnings as errors
	$(VENV)/bin/mkdocs build --strict

test-fast: setup
	$(VENV)/bin/ruff check .
	$(VENV)/bin/mypy
	$(PY) -m pytest -q -m "not slow" -x -n auto --dist loadfile

# the [ray] extra needs cloudpickle < 3 (hydra-ray-launcher 1.2.2), so it has its own pins and venv
.venv-ray/.installed: pyproject.toml constraints-ray.txt
	test -x .venv-ray/bin/python || $(PYTHON) -m venv .venv-ray
	$(call install,.venv-ray,constraints-ray.txt,.[ray$(comma)test])
	touch $@

test-ray: .venv-ray/.installed
	.venv-ray/bin/python -m pytest -q -m ray

bench: setup
	$(PY) benchmarks/plant_step.py
	$(PY) benchmarks/closed_loop.py
	$(PY) benchmarks/motors.py
	$(PY) benchmarks/sensing.py
	$(PY) benchmarks/wind_field.py

bench-vs: setup  # make bench paired against another commit: make bench-vs OLD=<rev> (benchmarks/versus.py)
	$(PY) benchmarks/versus.py $(OLD)

sweep: setup
	$(PY) experiments/fly.py -m experiment=paper_wind

clean:  # the FMU and compiled graphs live in the user cache: rm -rf ~/.cache/quadnn
	rm -rf build outputs multirun results
