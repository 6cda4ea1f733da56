"""Every command the README and docs/ show runs as shown (issue 25): extracted from the Markdown,
not listed by hand, so a new command is checked the day it is written.

- ``quadnn-fly ...`` / ``python experiments/fly.py ...``: the overrides are composed by Hydra and
  built (every check that runs before flight), then flown shortened: 0.05 s on the eager backend
  (compiling takes minutes; the law is the same), except a command with timed events (the
  shortened flight would move them outside it: built only). A sweep (``-m``) is composed at
  the first value of each swept key (Hydra's own override parser expands it); ``hydra...``
  overrides (launchers, sweep directories) are Hydra's and left to it.
- ``python experiments|benchmarks/X.py --opt ...``: every option shown is one the script's
  ``--help`` lists.
- ``make T``: a target of the Makefile (``make -n``).

Commands with a placeholder (``<hash>``, ``DIR``, ``mypkg``, a file the reader supplies) are
left out, by the markers in ``PLACEHOLDERS``.
"""

from __future__ import annotations

import functools
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from hydra.core.override_parser.overrides_parser import OverridesParser

from quadnn.config import build, compose_config
from quadnn.simulation import fly

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
PLACEHOLDERS = ("<", "DIR", "CONTROLLER", "mypkg", "les.nc", "myconf")
FLY = ("quadnn-fly", "python experiments/fly.py")
SCRIPT = re.compile(r"^python ((?:experiments|benchmarks)/\w+\.py)")
MAKE = re.compile(r"^make [a-z-]+$")


def _snippets(text: str) -> list[str]:
    """Command candidates: each line of a fenced block (its comment cut off) and each inline code span."""
    out: list[str] = []
    for block in re.findall(r"```[a-z]*\n(.*?)```", text, flags=re.S):
        for line in block.splitlines():
            line = re.split(r"\s+#", line.strip().removeprefix("$ "), maxsplit=1)[0].strip()
            out.append(line)
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    out += [s.strip() for s in re.findall(r"`([^`\n]+)`", text)]
    return out


def _commands() -> list[tuple[str, str]]:
    found: dict[str, str] = {}
    for doc in DOCS:
        for s in _snippets(doc.read_text()):
            if (s.startswith(FLY) or SCRIPT.match(s) or MAKE.match(s)) and not any(p in s for p in PLACEHOLDERS):
                found.setdefault(s, doc.name)
    return sorted((src, cmd) for cmd, src in found.items())


COMMANDS = _commands()
FLIGHTS = [(src, c) for src, c in COMMANDS if c.startswith(FLY)]
SCRIPTS = [(src, c) for src, c in COMMANDS if SCRIPT.match(c) and " --" in c]
MAKES = [(src, c) for src, c in COMMANDS if MAKE.match(c)]


def test_the_docs_show_commands_of_every_kind():
    # the extraction itself: if the Markdown changed shape these lists would silently empty
    assert len(FLIGHTS) >= 20 and len(SCRIPTS) >= 4 and len(MAKES) >= 5, (len(FLIGHTS), len(SCRIPTS), len(MAKES))


def _first_of_each_sweep(args: list[str]) -> list[str]:
    parsed = OverridesParser.create().parse_overrides([a for a in args if not a.startswith("hydra")])
    out = []
    for o in parsed:
        if o.is_sweep_override():
            value = next(iter(o.sweep_string_iterator()))
            out.append(f"{o.get_key_element()}={value}")
        else:
            out.append(o.input_line)
    return out


@pytest.mark.slow  # ~25 flights, ~20 s together
@pytest.mark.parametrize(("doc", "command"), FLIGHTS, ids=[c for _, c in FLIGHTS])
def test_every_documented_flight_builds_and_flies(doc, command):
    args = shlex.split(command)[2 if command.startswith("python") else 1 :]
    args = [a for a in args if a not in ("-m", "--allow-failed")]
    overrides = _first_of_each_sweep(args)
    run = build(compose_config(overrides))  # as shown: every check before flight
    if run.events:
        return
    short = build(compose_config([*overrides, "sim.duration=0.05", "sim.transient=0", "sim.backend=eager"]))
    res = fly(short)
    assert res.summary["status"].iloc[0] == "ok", (doc, command, res.summary["reason"].iloc[0])


@pytest.mark.slow
@pytest.mark.parametrize(("doc", "command"), SCRIPTS, ids=[c for _, c in SCRIPTS])
def test_every_documented_script_option_exists(doc, command):
    script = SCRIPT.match(command).group(1)
    shown = set(re.findall(r"(?<!\S)(--[a-z][a-z-]*)", command))
    help_text = _help(script)
    assert shown <= set(re.findall(r"--[a-z][a-z-]*", help_text)), (doc, command, help_text)


@functools.cache
def _help(script: str) -> str:
    """``python <script> --help``'s output, once per script (9 commands show 4 scripts: ~8 s each)."""
    return subprocess.run([sys.executable, str(ROOT / script), "--help"], capture_output=True, text=True,
                          timeout=120, check=True).stdout  # fmt: skip


@pytest.mark.parametrize(("doc", "command"), MAKES, ids=[c for _, c in MAKES])
def test_every_documented_make_target_exists(doc, command):
    target = shlex.split(command)[1]
    r = subprocess.run(["make", "-n", "-C", str(ROOT), target], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, (doc, command, r.stderr)


def test_one_override_swaps_one_networks_architecture():
    # README (Extending): `network/position=rbf` swaps the position network only
    run = build(compose_config(["network/position=rbf"]))
    assert run.networks.position.architecture == "rbf" and type(run.networks.position).__name__ == "RBFParams"
    assert run.networks.attitude.architecture == "mlp"
