"""User plug-ins: modules imported before a config is built, in every process that builds one.

A config's ``plugins: [mypkg.winds, ./my_controller.py]`` names modules (dotted, importable from
``sys.path``) or Python files; importing them runs their ``@register`` decorators, so the names
they register are known to validation and to the loop. :func:`quadnn.config.build` imports them,
and it runs in the main process and in every launcher worker (joblib, submitit, Ray): the task
function builds its job's config there.

What a plug-in contributes to a job's identity (:func:`digests`), the rule:

- the source of the named module itself, wherever it lives (site-packages included);
- the source of every module it depends on that lies *outside the environment* (not under
  ``sys.prefix``/``sys.base_prefix``/site-packages, and not quadnn, whose sources the code digest
  covers): the modules first imported while the plug-in was imported, and the modules its
  globals refer to (a module object, or a class/function defined in one), followed transitively.

The sources are read when the plug-in is imported, so the digest is of the code that runs. A
module in the environment (numpy, an installed package) counts through the environment's own
identity (torch's version is in the job id; the rest is the user's lock file), not file by file.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import site
import sys
import sysconfig
from collections.abc import Iterable
from pathlib import Path
from types import ModuleType

from quadnn.params import ConfigError

_IMPORTED: dict[str, ModuleType] = {}
_DIGESTS: dict[str, dict[str, str]] = {}  # plug-in name -> {source file: sha256 of its bytes}
_QUADNN = Path(__file__).resolve().parent


def import_plugins(names: Iterable[str]) -> list[ModuleType]:
    """Import each plug-in once per process; a missing one, or one that raises (``SystemExit``
    included), is a ConfigError naming it."""
    return [_import(str(n), i) for i, n in enumerate(names)]


def digests(names: Iterable[str]) -> dict[str, dict[str, str]]:
    """Plug-in name -> {source file -> SHA-256} of it and its out-of-environment dependencies
    (the rule in the module docstring); imports the plug-ins first if needed."""
    import_plugins(names)
    return {str(n): _DIGESTS[str(n)] for n in names}


def _import(name: str, i: int) -> ModuleType:
    if name in _IMPORTED:
        return _IMPORTED[name]
    before = set(sys.modules)
    try:
        if name.endswith(".py"):
            path = Path(name).expanduser().resolve()
            if not path.is_file():
                raise FileNotFoundError(f"no such file {path}")
            mod_name = f"quadnn_plugin_{path.stem}"
            spec = importlib.util.spec_from_file_location(mod_name, path)
            assert spec is not None and spec.loader is not None
            module = importlib.util.module_from_spec(spec)
            sys.modules[mod_name] = module
            try:
                spec.loader.exec_module(module)
            except BaseException:
                sys.modules.pop(mod_name, None)
                raise
        else:
            module = importlib.import_module(name)
    except (ImportError, FileNotFoundError) as exc:
        raise ConfigError(f"plugins[{i}] = {name!r}: cannot import it ({exc})") from None
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # SystemExit and anything else: the build fails with its message
        raise ConfigError(f"plugins[{i}] = {name!r}: importing it raised {type(exc).__name__}: {exc}") from None
    new = [sys.modules[m] for m in set(sys.modules) - before if m in sys.modules]
    _DIGESTS[name] = _sources(module, new)
    _IMPORTED[name] = module
    return module


def _environment_roots() -> list[Path]:
    paths = {sys.prefix, sys.base_prefix, sys.exec_prefix, *site.getsitepackages(), site.getusersitepackages()}
    paths |= {sysconfig.get_paths()[k] for k in ("stdlib", "platstdlib", "purelib", "platlib")}
    return [Path(p).resolve() for p in paths if p]


def _in_environment(path: Path, roots: list[Path]) -> bool:
    return path.is_relative_to(_QUADNN) or any(path.is_relative_to(r) for r in roots)


def _source_file(module: ModuleType) -> Path | None:
    f = getattr(module, "__file__", None)
    if not f:
        return None
    p = Path(f).resolve()
    return p if p.suffix in (".py", ".pyw") and p.is_file() else None


def _sources(plugin: ModuleType, imported: list[ModuleType]) -> dict[str, str]:
    """{file: sha256} of ``plugin`` and its dependencies outside the environment (see the rule)."""
    roots = _environment_roots()
    out: dict[str, str] = {}
    seen: set[str] = set()
    todo = [plugin, *imported]
    while todo:
        mod = todo.pop()
        if mod.__name__ in seen:
            continue
        seen.add(mod.__name__)
        src = _source_file(mod)
        if src is None or (mod is not plugin and _in_environment(src, roots)):
            continue
        out[str(src)] = hashlib.sha256(src.read_bytes()).hexdigest()
        for value in list(vars(mod).values()):  # what its globals refer to: modules, and where things live
            ref = value if isinstance(value, ModuleType) else sys.modules.get(_module_of(value))
            if isinstance(ref, ModuleType) and ref.__name__ not in seen:
                todo.append(ref)
    return dict(sorted(out.items()))


def _module_of(value: object) -> str:
    """The name of the module ``value`` (a class, function, instance) was defined in, or ``""``."""
    try:
        name = getattr(value, "__module__", "")
    except Exception:  # a proxy that raises on attribute access
        return ""
    return name if isinstance(name, str) else ""
