"""Config composition: every option of every group composes and validates; bad input names the key."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml
from hydra import compose, initialize_config_dir
from hydra.errors import ConfigCompositionException
from omegaconf.errors import ConfigKeyError, ValidationError

from quadnn import config as qconfig
from quadnn.config import Config
from quadnn.params import ConfigError

ROOT = Path(__file__).resolve().parent.parent

CONF = Path(__file__).resolve().parent.parent / "conf"  # the checkout's; installed: quadnn.conf.CONF_DIR
GROUPS = [
    "vehicle",
    "plant",
    "controller",
    "network",
    "network/position",
    "network/attitude",
    "wind",
    "trajectory",
    "sim",
    "variant",
]
qconfig.register()


def _options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


def _compose(*overrides: str):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose("config", overrides=list(overrides))


@pytest.mark.slow
@pytest.mark.parametrize("group,option", [(g, o) for g in GROUPS for o in _options(g)])
def test_every_option_of_every_group_composes_and_validates(group, option):
    cfg = _compose(f"{group}={option}")
    run = qconfig.build(cfg)
    assert run.cfg.sim.rate > 0 and run.trajectory is not None and run.wind is not None


@pytest.mark.slow
@pytest.mark.parametrize("experiment", _options("experiment"))
def test_every_experiment_composes_and_validates(experiment):
    if experiment == "optuna_gains":
        pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    cfg = _compose(f"experiment={experiment}")
    qconfig.build(cfg)
    assert cfg.name == experiment


def test_paper_wind_and_activations_sweep_the_documented_grids():
    p = _compose("experiment=paper_wind", "hydra.mode=MULTIRUN")
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        h = compose("config", overrides=["experiment=paper_wind"], return_hydra_config=True).hydra
    assert dict(h.sweeper.params) == {
        "controller": "geometric,adaptive",
        "wind.speed": "0,4,8,12",
        "sim.seed": "range(0,5)",
    }
    assert p.wind.turbulence == "light"
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        a = compose("config", overrides=["experiment=activations", "network.position.activation=tanh"])
    assert a.network.attitude.activation == "tanh"  # both networks follow the swept value


@pytest.mark.slow
def test_every_variant_is_the_controller_and_networks_it_names():
    # conf/variant/<name>.yaml: the compare grid's rows, each exactly one controller (+ networks)
    want = {"geometric": ("geometric", "mlp"), "geometric_integral": ("geometric_integral", "mlp"),
            "l1": ("l1", "mlp"), "adaptive_mlp": ("adaptive", "mlp"), "adaptive_deep": ("adaptive", "deep"),
            "adaptive_rbf": ("adaptive", "rbf"), "adaptive_linear": ("adaptive", "linear")}  # fmt: skip
    ablation = {"adaptive_position_only": ("adaptive", "mlp", "none")}  # experiment=ablation's extra row
    assert set(_options("variant")) == set(want) | set(ablation)
    for v, (ctrl, *arch) in {**{k: (c, a, a) for k, (c, a) in want.items()}, **ablation}.items():
        run = qconfig.build(_compose(f"variant={v}"))
        got = (run.controller.name, run.networks.position.architecture, run.networks.attitude.architecture)
        assert got == (ctrl, *arch), v
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        h = compose("config", overrides=["experiment=compare"], return_hydra_config=True).hydra
    params = dict(h.sweeper.params)
    assert set(params["variant"].split(",")) == set(want) and params["trajectory"] == "figure8,helix"
    assert params["wind.speed"] == "0,4,8,12" and params["sim.seed"] == "range(0,5)"
    assert params["sensing"] == "ideal,indoor,outdoor"  # issue 29's realism axis, on the Iris motors
    run = qconfig.build(_compose("experiment=compare"))
    assert (run.vehicle.tau_up, run.vehicle.tau_down) == (0.0125, 0.025)
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        h = compose("config", overrides=["experiment=ablation"], return_hydra_config=True).hydra
    params = dict(h.sweeper.params)
    assert params["variant"] == "geometric,adaptive_position_only,adaptive_mlp"
    assert params["vehicle"] == "paper,stiff_rotor"


@pytest.mark.parametrize(
    "override, error, words",
    [
        ("vehicle.mas=5", ConfigCompositionException, ["mas", "Vehicle"]),
        ("vehicle.m=heavy", ConfigCompositionException, ["heavy", "m"]),
        ("sim.rate=fast", ConfigCompositionException, ["fast", "rate"]),
        ("wind=hurricane", ConfigCompositionException, ["hurricane", "paper", "gusty"]),
        ("controller=pid9", ConfigCompositionException, ["pid9", "adaptive", "geometric"]),
    ],
)
def test_composition_errors_name_the_key_and_the_choices(override, error, words):
    with pytest.raises(error) as exc:
        _compose(override)
    text = str(exc.value) + str(exc.value.__cause__ or "")
    for w in words:
        assert w in text, (w, text)


@pytest.mark.parametrize(
    "override, words",
    [
        ("vehicle.m=-1", ["vehicle.m", "> 0"]),
        ("vehicle.J=[0.08,0,0.13]", ["vehicle.J", "three inertias > 0"]),
        ("sim.rate=0", ["sim.rate", "> 0"]),
        ("sim.transient=30", ["sim.transient", "[0, duration)"]),
        ("network.position.activation=relu9", ["network.position.activation", "relu9", "sigmoid", "tanh"]),
        ("network.attitude.features=quaternion", ["network.attitude.features", "rotmat", "euler"]),
        ("network.position.hidden=0", ["network.position.hidden", ">= 1"]),
        ("controller.name=lqr", ["controller.name", "lqr", "adaptive", "geometric"]),
        ("wind.turbulence=extreme", ["wind.turbulence", "extreme", "light", "moderate", "severe"]),
        ("wind.speed=-3", ["wind.speed", ">= 0"]),
        ("trajectory.name=spiral", ["trajectory.name", "spiral", "figure8", "helix"]),
        ("+trajectory.params.radius=2", ["trajectory.params", "radius", "size"]),
        ("plant.fmu=/nonexistent/Q.fmu", ["plant.fmu", "no such file"]),
        ("vehicle.omega_max=-1", ["vehicle.omega_max"]),
    ],
)
def test_validation_errors_name_the_key_and_what_is_allowed(override, words):
    cfg = _compose(override)
    with pytest.raises(ConfigError) as exc:
        qconfig.build(cfg)
    for w in words:
        assert w in str(exc.value), (w, str(exc.value))


def test_structured_schema_rejects_unknown_keys_directly():
    from omegaconf import OmegaConf

    with pytest.raises(ConfigKeyError):
        OmegaConf.merge(qconfig.schema(), {"sim": {"durration": 3}})
    with pytest.raises(ValidationError):
        OmegaConf.merge(qconfig.schema(), {"sim": {"rate": "fast"}})
    # a network node is an open mapping (architectures have their own keys): checked in build()
    with pytest.raises(ConfigError, match=r"network\.position\.hidden = 'wide': must be an integer >= 1"):
        qconfig.build(_compose("network.position.hidden=wide"))


@pytest.mark.parametrize("group", ["vehicle", "controller", "sim", "plant"])
def test_the_default_config_files_agree_with_the_dataclass_defaults(group):
    # the parameter dataclasses are the source of every default; the default option of each
    # group (conf/config.yaml) may restate them for the reader, but must not disagree
    composed = {k: v for k, v in qconfig.flatten(_compose()).items() if k.startswith(group + ".")}
    source = {k: v for k, v in qconfig.flatten(qconfig.Config()).items() if k.startswith(group + ".")}
    assert composed == source


def test_the_default_networks_agree_with_the_dataclass_defaults():
    # conf/network/paper.yaml restates POSITION_NET / ATTITUDE_NET (the schema's nodes are open)
    from quadnn.params import ATTITUDE_NET, POSITION_NET

    nets = qconfig.build(_compose()).networks
    assert (nets.position, nets.attitude) == (POSITION_NET, ATTITUDE_NET)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["geometric_integral", "l1"])
def test_controller_option_files_restate_the_options_dataclass(name):
    # conf/controller/<name>.yaml restates its Options defaults for the reader (the node is open)
    from quadnn.controllers import CONTROLLERS

    run = qconfig.build(_compose(f"controller={name}"))
    assert run.controller.options == CONTROLLERS[name].Options()


def test_another_architecture_takes_only_its_own_keys():
    run = qconfig.build(_compose("network=linear"))
    assert run.networks.position.architecture == "linear" and run.networks.attitude.W_max == 5.0
    with pytest.raises(ConfigError, match=r"network\.position\.hidden: not a key of architecture 'linear'"):
        qconfig.build(_compose("network=linear", "+network.position.hidden=5"))


def test_the_fmu_parameter_defaults_agree_with_the_vehicle_dataclass():
    from quadnn.fmu import variables
    from quadnn.params import Vehicle

    starts = {v.name: v.start for v in variables.PARAMETERS}
    for name, value in Vehicle().fmu_params().items():
        assert starts[name] == value, name


@pytest.mark.slow
def test_config_validation_imports_no_simulation_module():
    import subprocess
    import sys

    code = "import sys, quadnn.config; print(sorted(m for m in sys.modules if m.startswith('quadnn.simulation')))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_flatten_gives_one_column_per_leaf():
    flat = qconfig.flatten(_compose())
    assert flat["vehicle.m"] == 4.34 and flat["network.position.activation"] == "sigmoid"
    assert flat["vehicle.J"] == [0.082, 0.0845, 0.1377] and flat["sim.rate"] == 500.0  # lists stay lists
    extra = qconfig.flatten(_compose("+wind.extra=[{kind: sinusoid, amplitude: [1, 0, 0], period: 2.0}]"))
    assert extra["wind.extra"] == ['{"amplitude": [1, 0, 0], "kind": "sinusoid", "period": 2.0}']  # JSON items


def _defaults_restated(path: Path, data: dict, base: Any, prefix: str = "") -> list[tuple[str, Any, Any, str]]:
    """(key, YAML value, dataclass default, the YAML line) for each leaf of ``data`` that restates a
    field of the dataclass ``base`` with another value."""
    import dataclasses

    lines = path.read_text().splitlines()
    out = []
    for k, v in data.items():
        if k == "defaults" or not dataclasses.is_dataclass(base) or not hasattr(base, k):
            continue
        d = getattr(base, k)
        if isinstance(v, dict) and dataclasses.is_dataclass(d):
            out += _defaults_restated(path, v, d, f"{prefix}{k}.")
        elif (list(d) if isinstance(d, tuple) else d) != v:
            line = next((ln for ln in lines if ln.lstrip().startswith(f"{k}:")), "")
            out.append((f"{prefix}{k}", v, d, line))
    return out


def test_a_yaml_file_never_restates_a_dataclass_default_with_another_value_without_saying_so():
    # the group options conf/config.yaml picks by default restate the schema's defaults, and every
    # position option of conf/network/position/ restates its architecture's parameter dataclass
    # (what a missing key takes); a different value must say so on its line ("default"). The
    # attitude options of architectures other than mlp have no dataclass defaults of their own: free.
    from quadnn.nn.approximator import ARCHITECTURES
    from quadnn.params import ATTITUDE_NET, POSITION_NET

    conf = ROOT / "conf"
    chosen = {next(iter(d)): d[next(iter(d))] for d in yaml.safe_load((conf / "config.yaml").read_text())["defaults"]
              if isinstance(d, dict) and not next(iter(d)).startswith("override")}  # fmt: skip
    schema = Config()
    silent = []
    for group, option in chosen.items():
        if option is None:
            continue
        path = conf / group / f"{option}.yaml"
        base = getattr(schema, group)
        if group == "network":  # a defaults list: one option of network/position and of network/attitude
            picks = {k: v for d in yaml.safe_load(path.read_text())["defaults"] for k, v in d.items()}
            found = []
            for k, net in (("position", POSITION_NET), ("attitude", ATTITUDE_NET)):
                sub = conf / "network" / k / f"{picks[k]}.yaml"
                found += [
                    (f"{sub.name}:{r[0]}", *r[1:])
                    for r in _defaults_restated(sub, yaml.safe_load(sub.read_text()), net)
                ]
        elif group == "trajectory":  # the builder's keyword defaults are the dataclass defaults of a trajectory
            import inspect

            from quadnn.trajectory import TRAJECTORIES

            data, text = yaml.safe_load(path.read_text()), path.read_text()
            sig = {k: p.default for k, p in inspect.signature(TRAJECTORIES[data["name"]]).parameters.items()}
            sig = {k: list(d) if isinstance(d, tuple) else d for k, d in sig.items()}
            found = [(f"params.{k}", v, sig[k], text) for k, v in data.get("params", {}).items() if sig[k] != v]
        else:
            found = _defaults_restated(path, yaml.safe_load(path.read_text()) or {}, base)
        silent += [(str(path.name), *r[:3]) for r in found if "default" not in r[3].partition("#")[2]]
    for path in sorted((conf / "network" / "position").glob("*.yaml")):
        position = yaml.safe_load(path.read_text())
        arch = position.get("architecture", "mlp")
        if arch == "mlp":  # mlp is the default choice's, checked above
            continue
        found = _defaults_restated(path, position, ARCHITECTURES[arch].Params(), "position.")
        silent += [(str(path.name), *r[:3]) for r in found if "default" not in r[3].partition("#")[2]]
    assert silent == []


def test_the_defaults_check_has_teeth(tmp_path):
    from quadnn.nn.rbf import RBFParams

    f = tmp_path / "rbf.yaml"
    f.write_text("architecture: rbf\ngamma_w: 8.5\nkappa: 0.001\n")
    assert [r[:3] for r in _defaults_restated(f, yaml.safe_load(f.read_text()), RBFParams())] == [("gamma_w", 8.5, 4.0)]


@pytest.mark.slow
def test_swapping_one_networks_architecture_is_one_override():
    from quadnn.nn.linear import LinearParams
    from quadnn.nn.rbf import RBFParams
    from quadnn.params import ATTITUDE_NET, POSITION_NET

    run = qconfig.build(_compose("network/position=linear"))
    assert run.networks.position == LinearParams() and run.networks.attitude == ATTITUDE_NET
    run = qconfig.build(_compose("network/attitude=rbf"))
    assert run.networks.position == POSITION_NET and isinstance(run.networks.attitude, RBFParams)
    assert run.networks.attitude.spread == 0.5  # conf/network/attitude/rbf.yaml: the attitude's own
    # setting the key alone keeps the mlp's other keys: refused, saying which override does it
    with pytest.raises(ConfigError, match=r"not a key of architecture 'linear'.*network/position=linear"):
        qconfig.build(_compose("network.position.architecture=linear"))
