"""User plug-ins: a wind model registered in a module outside quadnn flies in a joblib sweep."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from quadnn.params import ConfigError
from quadnn.plugins import import_plugins

FLY = Path(__file__).resolve().parent.parent / "experiments" / "fly.py"

# A user's own package: one wind model, registered under a new name. The pulse is exactly
# representable on the 500 Hz grid, so the logged wind can be compared for equality.
PLUGIN = '''
import numpy as np
from quadnn.wind import WindModel, register


@register("pulse")
class Pulse(WindModel):
    """``amplitude`` m/s along e1 while start <= t < start + width, else calm."""

    def __init__(self, amplitude: float, start: float, width: float) -> None:
        self.amplitude, self.start, self.width = amplitude, start, width

    def sampler(self, dt, rngs):
        B = len(rngs)

        def sample(t):
            on = self.start <= t < self.start + self.width
            return np.tile([self.amplitude if on else 0.0, 0.0, 0.0], (B, 1))

        return sample
'''


@pytest.mark.slow
def test_a_wind_registered_outside_quadnn_flies_in_a_joblib_sweep(tmp_path):
    pkg = tmp_path / "userpkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "winds.py").write_text(textwrap.dedent(PLUGIN))
    sweep = tmp_path / "sweep"
    env = {**os.environ, "PYTHONPATH": f"{tmp_path}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    args = [
        "-m", "experiment=smoke", "plugins=[userpkg.winds]", "wind=none",
        "+wind.extra=[{kind: pulse, amplitude: 3.0, start: 0.2, width: 0.3}]",
        "sim.seed=0,1", "hydra/launcher=local", f"hydra.sweep.dir={sweep}",
    ]  # fmt: skip
    r = subprocess.run([sys.executable, str(FLY), *args], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-3000:]
    results = pd.read_parquet(sweep / "results.parquet")
    assert sorted(results["status"]) == ["ok", "ok"], results[["status", "reason"]]
    for job in ("0", "1"):  # each joblib worker imported the plug-in before building its config
        ts = pd.read_parquet(sweep / job / "timeseries.parquet")
        on = (ts.t >= 0.2 - 1e-9) & (ts.t < 0.5 - 1e-9)
        np.testing.assert_array_equal(ts.vw_1[on], 3.0)
        np.testing.assert_array_equal(ts.vw_1[~on], 0.0)


def test_a_missing_plugin_is_a_config_error_naming_it(tmp_path):
    with pytest.raises(ConfigError, match=r"plugins\[0\] = 'nopkg\.winds': cannot import it"):
        import_plugins(["nopkg.winds"])
    with pytest.raises(ConfigError, match=r"plugins\[1\] = .*gone\.py.*no such file"):
        import_plugins(["json", str(tmp_path / "gone.py")])


def test_a_plugin_file_path_is_imported_once(tmp_path):
    f = tmp_path / "counting.py"
    f.write_text("import builtins\nbuiltins.quadnn_plugin_loads = getattr(builtins, 'quadnn_plugin_loads', 0) + 1\n")
    import builtins

    import_plugins([str(f)])
    import_plugins([str(f)])
    assert builtins.quadnn_plugin_loads == 1


# A user's controller with an option of its own: one module (registered with its options
# dataclass) and the config keys controller.name / controller.options.
CONTROLLER_PLUGIN = """
from dataclasses import dataclass
from typing import Any, NamedTuple

import torch
from quadnn.controllers import GeometricController, register
from quadnn.ranges import check_fields, num


@dataclass(frozen=True)
class ThrustBias:
    bias: float = num(0.0, ge=-5, le=5)  # N added to the total thrust

    def validate(self, prefix):
        check_fields(self, prefix)


class Params(NamedTuple):
    geometric: Any
    bias: torch.Tensor


class Biased(GeometricController):
    name = "biased"

    def __init__(self, m, J, g, gains, options):
        super().__init__(m, J, g, gains)
        self.options = options

    def parameters(self, dt):
        return Params(self.geometric_parameters(dt), torch.tensor(self.options.bias, dtype=torch.float64))

    def law(self, x, v, R, Omega, xd, b1d, state, p):
        out, nxt = super().law(x, v, R, Omega, xd, b1d, state, p.geometric)
        out.f = out.f + p.bias
        return out, nxt


@register("biased", options=ThrustBias)
def build(vehicle, params, networks):
    return Biased(vehicle.m, vehicle.J, vehicle.g, params.gains, params.options)
"""


def test_a_controller_with_its_own_option_registered_outside_quadnn(tmp_path):
    from quadnn.config import Config, build
    from quadnn.params import ControllerParams, SimParams
    from quadnn.simulation import fly

    f = tmp_path / "biased_controller.py"
    f.write_text(textwrap.dedent(CONTROLLER_PLUGIN))
    sim = SimParams(duration=0.02, transient=0.0)

    def first_thrust(options: dict) -> float:
        cfg = Config(plugins=[str(f)], controller=ControllerParams(name="biased", options=options), sim=sim)
        return float(fly(build(cfg)).timeseries["f"].iloc[0])

    # the option reaches the law: the first period's thrust moves by exactly the bias (1 ulp of 42 N)
    assert first_thrust({"bias": 1.5}) - first_thrust({}) == pytest.approx(1.5, abs=1e-12)
    with pytest.raises(ConfigError, match=r"controller\.options\.bias = 9: must be a finite number >= -5 and <= 5"):
        build(Config(plugins=[str(f)], controller=ControllerParams(name="biased", options={"bias": 9}), sim=sim))
