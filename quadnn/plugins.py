"""User plug-ins: modules imported before a config is built, in every process that builds one.

A config's ``plugins: [mypkg.winds, ./my_controller.py]`` names modules (dotted, importable from
``sys.path``) or Python files; importing them runs their ``@register`` decorators, so the names
they register are known to validation and to the loop. :func:`quadnn.config.build` imports them,
and it runs in the main process and in every launcher worker (joblib, submitit, Ray): the task
function builds its job's config there.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from collections.abc import Iterable
from pathlib import Path
from types import ModuleType

from quadnn.params import ConfigError

_IMPORTED: dict[str, ModuleType] = {}


def import_plugins(names: Iterable[str]) -> list[ModuleType]:
    """Import each plug-in once per process; a missing one is a ConfigError naming it."""
    return [_import(str(n), i) for i, n in enumerate(names)]


def _import(name: str, i: int) -> ModuleType:
    if name in _IMPORTED:
        return _IMPORTED[name]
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
            spec.loader.exec_module(module)
        else:
            module = importlib.import_module(name)
    except (ImportError, FileNotFoundError) as exc:
        raise ConfigError(f"plugins[{i}] = {name!r}: cannot import it ({exc})") from None
    _IMPORTED[name] = module
    return module
