"""The shape of the code that keeps it readable: short functions, array positions from one module."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parent.parent / "quadnn"
SOURCES = sorted(PKG.rglob("*.py"))
MAX_LINES = 60  # issue 8: "no function in quadnn/ longer than about 60 lines"
# names under which the plant's state, output and input arrays travel in the package
PLANT_ARRAYS = {"out", "y", "inputs", "_in_c", "_out_c", "state_out"}


def _functions(tree: ast.AST):
    return [n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef)]


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(PKG)))
def test_no_function_is_longer_than_60_lines(path):
    long = [(f.name, f.end_lineno - f.lineno + 1) for f in _functions(ast.parse(path.read_text()))]
    assert [x for x in long if x[1] > MAX_LINES] == []


def _numeric_subscripts(source: str) -> list[str]:
    """Subscripts of a plant array (by its name) with an integer literal in the index."""
    bad = []
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.Subscript):
            continue
        target = node.value
        name = target.id if isinstance(target, ast.Name) else target.attr if isinstance(target, ast.Attribute) else ""
        if name in PLANT_ARRAYS and any(
            isinstance(c, ast.Constant) and isinstance(c.value, int) for c in ast.walk(node.slice)
        ):
            bad.append(f"line {node.lineno}: {ast.unparse(node)}")
    return bad


@pytest.mark.parametrize("path", [p for p in SOURCES if p.name != "layout.py"], ids=lambda p: p.name)
def test_plant_arrays_are_indexed_by_name_not_by_number(path):
    # quadnn/layout.py (generated from fmu/variables.py) is the one place where names become positions
    assert _numeric_subscripts(path.read_text()) == []


def test_the_numeric_slice_check_has_teeth():
    # it flags what the loop used to do
    assert len(_numeric_subscripts("def f(plant, y):\n    return plant.out[:, 14], y[:, 1:19]\n")) == 2


def test_the_project_stands_on_its_own_without_the_design_notes_beside_it():
    # a clone has no ../shared/: every reference to the model goes to docs/model.md, which has the
    # sections that code and tests cite ("docs/model.md section N", N = 1..11)
    root = PKG.parent
    files = [p for ext in ("py", "c", "h", "md", "yaml") for d in ("quadnn", "fmu", "tests", "conf", "experiments",
             "benchmarks", "docs") for p in (root / d).rglob(f"*.{ext}")] + [root / "README.md"]  # fmt: skip
    outside = [str(p.relative_to(root)) for p in files if "shared/" + "DESIGN" in p.read_text(errors="replace")]
    assert outside == []
    model = (root / "docs" / "model.md").read_text()
    cited = {int(n) for p in files for n in re.findall(r"docs/model\.md section (\d+)", p.read_text())}
    assert cited and all(f"\n## {n}. " in model for n in cited)


def test_every_data_directory_of_the_package_is_listed_in_pyproject():
    # setuptools warns (and may one day drop the files) for data in a directory not in `packages`
    import tomllib

    root = PKG.parent
    setup = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]
    mapped = {v: k for k, v in setup["package-dir"].items()} | {"quadnn": "quadnn"}
    dirs = set()
    for top, name in mapped.items():
        for d in [root / top, *(p for p in (root / top).rglob("*") if p.is_dir())]:
            if "__pycache__" not in d.parts and any(f.is_file() for f in d.iterdir()):
                dirs.add(".".join([name, *d.relative_to(root / top).parts]))
    assert sorted(dirs - set(setup["packages"])) == []


def _module_imports(name: str, path: Path, modules: set[str]) -> set[str]:
    """The quadnn modules ``name`` imports at module level (not inside functions, not under
    ``TYPE_CHECKING`` or ``__name__ == "__main__"``); ``from pkg import sub`` counts as importing
    ``pkg.sub`` alone."""
    out: set[str] = set()
    stack: list[ast.AST] = list(ast.parse(path.read_text()).body)
    while stack:
        n = stack.pop()
        if isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef):
            continue
        if isinstance(n, ast.If) and isinstance(n.test, ast.Name) and n.test.id == "TYPE_CHECKING":
            continue
        if isinstance(n, ast.If) and ast.unparse(n.test) == "__name__ == '__main__'":
            continue  # runs only as a script (python -m), never when the module is imported
        if isinstance(n, ast.Import):
            out |= {a.name for a in n.names}
        elif isinstance(n, ast.ImportFrom):
            parts = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
            base = ".".join(parts[: len(parts) - n.level + 1] if n.level else [])
            module = ".".join(p for p in (base, n.module or "") if p) if n.level else (n.module or "")
            subs = {f"{module}.{a.name}" for a in n.names} & modules
            out |= subs if subs else {module}
        stack.extend(ast.iter_child_nodes(n))
    return (out & modules) - {name}


def test_the_module_level_import_graph_of_quadnn_has_no_cycle():
    paths = {".".join(p.relative_to(PKG.parent).with_suffix("").parts).removesuffix(".__init__"): p for p in SOURCES}
    graph = {m: _module_imports(m, p, set(paths)) for m, p in paths.items()}
    done: set[str] = set()

    def visit(m: str, path: list[str]) -> list[str] | None:
        if m in path:
            return path[path.index(m) :] + [m]
        if m in done:
            return None
        for d in sorted(graph[m]):
            if cycle := visit(d, [*path, m]):
                return cycle
        done.add(m)
        return None

    cycles = [c for m in sorted(graph) if (c := visit(m, []))]
    assert cycles == []
    assert graph["quadnn.config"] >= {"quadnn.params", "quadnn.plugins"}  # the walk sees real imports


def test_every_module_the_control_period_imports_keys_its_artifact():
    # a compiled artifact is named by the digest of aot.GRAPH_SOURCES: a module the traced period
    # runs but the digest misses flies a stale artifact after an edit (the sensors and estimators,
    # until 2026-12-24). The walk starts at the period and at the packages its controllers come from
    from quadnn.compiled import aot

    paths = {".".join(p.relative_to(PKG.parent).with_suffix("").parts).removesuffix(".__init__"): p for p in SOURCES}
    todo = ["quadnn.period", *(m for m in paths if m.startswith(("quadnn.controllers", "quadnn.nn")))]
    reached: set[str] = set()
    while todo:
        m = todo.pop()
        if m not in reached:
            reached.add(m)
            todo.extend(_module_imports(m, paths[m], set(paths)))
    covered = {*aot.GRAPH_SOURCES, *aot.NOT_TRACED}
    rel = {paths[m].relative_to(PKG).as_posix() for m in reached}
    missing = sorted(r for r in rel if r not in covered and r.split("/")[0] not in covered)
    assert missing == []
    assert {"period.py", "estimators/ekf.py", "sensors/imu.py", "nn/deep.py"} <= rel  # the walk sees the period


#: the imports inside functions that are allowed, and why: each is of a module a run may never need
LAZY_IMPORTS = {
    ("quadnn/wind/tabulated.py", "netCDF4"): "optional dependency (the [netcdf] extra)",
    # Inductor's import takes ~1.8 s and only a compiling process needs it (loading an artifact
    # does not): every eager run, sweep worker and `quadnn-collect` would pay it at start-up
    ("quadnn/compiled/aot.py", "torch._inductor"): "imported only to compile",
    ("quadnn/compiled/aot.py", "torch._inductor.codegen"): "imported only to compile",
    ("quadnn/compiled/aot.py", "torch._inductor.codegen.cpp_wrapper_cpu_array_ref"): "imported only to compile",
    # matplotlib's import takes ~0.45 s and only a run that draws needs it: every experiment's sweep
    # jobs run with figures: false
    ("quadnn/plots.py", "matplotlib"): "imported only to draw",
    ("quadnn/plots.py", "matplotlib.pyplot"): "imported only to draw",
}


def _function_local_imports(path: Path, root: Path = PKG.parent) -> set[tuple[str, str]]:
    """``(file, module)`` of every import inside a function (or method) of ``path``."""
    out = set()
    for fn in ast.walk(ast.parse(path.read_text())):
        if isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef):
            for n in ast.walk(fn):
                if isinstance(n, ast.Import | ast.ImportFrom):
                    names = [n.module or ""] if isinstance(n, ast.ImportFrom) else [a.name for a in n.names]
                    out |= {(path.relative_to(root).as_posix(), m) for m in names}
    return out


def test_quadnn_imports_inside_functions_only_what_a_run_may_never_need():
    # issue 25: a function-local import hides an import cycle; the tables in quadnn.registry and the
    # CLI in quadnn.apps removed the ones that did. What is left is optional or heavy, listed above.
    found = set().union(*(_function_local_imports(p) for p in SOURCES))
    assert sorted(found - set(LAZY_IMPORTS)) == []
    assert set(LAZY_IMPORTS) <= found  # (a stale entry is removed from the list)


def test_the_function_local_import_check_has_teeth(tmp_path):
    fake = tmp_path / "quadnn" / "x.py"
    fake.parent.mkdir()
    body = "import math\n\nclass A:\n    def f(self):\n        from quadnn import config\n        import os, sys\n"
    fake.write_text(body)
    assert _function_local_imports(fake, tmp_path) == {("quadnn/x.py", m) for m in ("quadnn", "os", "sys")}


def _private_uses(source: str) -> list[str]:
    """``obj._name`` attribute reads in ``source`` where ``obj`` is not ``self`` (another object's privates)."""
    tree = ast.parse(source)
    return sorted({f"{ast.unparse(n.value)}.{n.attr}" for n in ast.walk(tree) if isinstance(n, ast.Attribute)
                   and n.attr.startswith("_") and not n.attr.startswith("__")
                   and not (isinstance(n.value, ast.Name) and n.value.id in ("self", "cls"))})  # fmt: skip


def test_the_native_loop_uses_public_interfaces_of_the_plant_the_control_step_and_the_recorder():
    # issue 25: the C loop's Python side binds the plant through BatchPlant.batch_call() and the control
    # step and recorder through their documented attributes, never their private ones
    uses = _private_uses((PKG / "compiled" / "native_loop.py").read_text())
    assert [u for u in uses if u.split(".")[0] in ("plant", "cs", "rec", "f", "flight")] == []
    assert _private_uses("x = plant._fn\ny = self._w\n") == ["plant._fn"]  # the check has teeth


@pytest.mark.slow
def test_a_table_registers_its_built_ins_on_first_read_without_an_import_of_its_home():
    # quadnn.registry: params checks controller.name without importing quadnn.controllers; the
    # table imports its home when first read, so the built-ins are there
    code = (
        "import sys; import quadnn.params as p; assert 'quadnn.controllers' not in sys.modules; "
        "assert 'l1' in p.CONTROLLERS and 'quadnn.controllers' in sys.modules; "
        "from quadnn.registry import ACTIVATIONS, SENSORS; print(sorted(ACTIVATIONS), sorted(SENSORS))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["['gaussian',", "'sigmoid',", "'silu',", "'softsign',", "'tanh']", "['fix',", "'imu']"]


def test_every_architectures_parameters_keep_the_contract_the_controller_reads():
    # quadnn.nn.approximator.ApproximatorParams: the adaptive controller reads `features` and `c`
    # of whichever architecture a slot holds, and make_approximator its `architecture`; a
    # parameter class without one of them fails the protocol check
    from dataclasses import dataclass

    from quadnn.nn.approximator import ARCHITECTURES, ApproximatorParams
    from quadnn.nn.features import FEATURES

    for name, cls in ARCHITECTURES.items():
        p = cls.Params()
        assert isinstance(p, ApproximatorParams), name
        assert p.architecture == name and p.features in FEATURES and p.c > 0, name
        p.validate("network.position")  # the defaults are in range

    @dataclass(frozen=True)
    class NoFeatures:
        architecture: str = "x"
        c: float = 1.0

        def validate(self, prefix: str) -> None: ...

    assert not isinstance(NoFeatures(), ApproximatorParams)
