"""Every bad input is caught before flight, with a ConfigError naming the key and what is allowed.

One table: the override a user would type (Hydra syntax, composed on conf/) and the words the
message must contain. It covers every case of issue 9 (NaN/inf in winds, gusts, CSV contents,
time_scale, network gains, trajectory parameters, vehicle.J, C_d, d_v; period = 0; broken FMU
files; seed = -1; altitude = -5; flights that fly nothing; unbounded work) and more.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from quadnn import config as qconfig
from quadnn.params import ConfigError

CONF = Path(__file__).resolve().parent.parent / "conf"
qconfig.register()


def _files(tmp: Path) -> dict[str, Path]:
    f = {}
    f["nan_csv"] = tmp / "nan.csv"
    f["nan_csv"].write_text("t,vw_1,vw_2,vw_3\n0,1,0,0\n1,nan,0,0\n")
    f["nan_t_csv"] = tmp / "nan_t.csv"
    f["nan_t_csv"].write_text("t,vw_1,vw_2,vw_3\n0,1,0,0\nnan,2,0,0\n")
    f["text_csv"] = tmp / "text.csv"
    f["text_csv"].write_text("t,vw_1,vw_2,vw_3\n0,1,0,0\n1,fast,0,0\n")
    f["good_csv"] = tmp / "good.csv"
    f["good_csv"].write_text("t,vw_1,vw_2,vw_3\n0,1,0,0\n1,2,0,0\n")
    f["not_zip"] = tmp / "notzip.fmu"
    f["not_zip"].write_bytes(b"this is not an FMU")
    f["truncated"] = tmp / "truncated.fmu"
    with zipfile.ZipFile(tmp / "full.zip", "w") as z:
        z.writestr("modelDescription.xml", "<fmiModelDescription " + "x" * 5000)
    f["truncated"].write_bytes((tmp / "full.zip").read_bytes()[:200])
    f["empty_zip"] = tmp / "empty.fmu"
    with zipfile.ZipFile(f["empty_zip"], "w") as z:
        z.writestr("readme.txt", "no model description")
    f["dir"] = tmp / "adir.fmu"
    f["dir"].mkdir()
    return f


CASES = [
    # (overrides, words in the message); @name@ is a file made by _files
    (["wind.direction=nan"], ["wind.direction", "finite"]),
    (["wind.direction=inf"], ["wind.direction", "finite"]),
    (["wind.speed=nan"], ["wind.speed", "finite"]),
    (["wind.speed=200"], ["wind.speed", "<= 100"]),
    (["wind.gust.amplitude=[0,nan,0]"], ["wind.gust.amplitude", "finite"]),
    (["wind.gust.start=nan"], ["wind.gust.start", "finite"]),
    (["wind.gust.duration=0"], ["wind.gust.duration", "> 0"]),
    (["wind.altitude=-5"], ["wind.altitude", ">= 3.048", "1000 ft"]),
    (["+wind.extra=[{kind:csv,path:@nan_csv@}]"], ["wind.extra[0]", "non-finite value in data row 2"]),
    (["+wind.extra=[{kind:csv,path:@nan_t_csv@}]"], ["wind.extra", "non-finite value"]),
    (["+wind.extra=[{kind:csv,path:@text_csv@}]"], ["wind.extra[0]", "non-numeric"]),
    (["+wind.extra=[{kind:csv,path:@good_csv@,time_scale:nan}]"], ["wind.extra", "time_scale", "finite"]),
    (["+wind.extra=[{kind:csv,path:@good_csv@,time_scale:0}]"], ["wind.extra[0]", "time_scale", "> 0"]),
    (["+wind.extra=[{kind:sinusoid,frequency:[inf,0,0]}]"], ["wind.extra", "finite"]),
    (["+wind.extra=[{kind:gust,start:nan}]"], ["wind.extra", "finite"]),
    (["network.position.init_scale=nan"], ["network.position.init_scale", "finite"]),
    (["network.position.kappa=inf"], ["network.position.kappa", "finite"]),
    (["network.attitude.gamma_w=nan"], ["network.attitude.gamma_w", "finite"]),
    (["network.position.hidden=1.5"], ["network.position.hidden", "integer"]),
    (["network=linear", "network.position.W_max=nan"], ["network.position.W_max", "finite"]),
    (["trajectory.params.size=nan"], ["trajectory.params.size", "finite"]),
    (["trajectory.params.period=0"], ["trajectory.params", "figure8", "ZeroDivisionError"]),
    (["trajectory=helix", "trajectory.params.climb_rate=inf"], ["trajectory.params.climb_rate", "finite"]),
    (["vehicle.J=[0.08,nan,0.13]"], ["vehicle.J", "three inertias > 0"]),
    (["vehicle.m=nan"], ["vehicle.m", "finite", "> 0"]),
    (["vehicle.C_d=nan"], ["vehicle.C_d", "finite"]),
    (["vehicle.C_d=-0.1"], ["vehicle.C_d", ">= 0"]),
    (["vehicle.C_alpha=-1"], ["vehicle.C_alpha", ">= 0"]),
    (["vehicle.K_beta=-1"], ["vehicle.K_beta", ">= 0"]),
    (["vehicle.d_v=nan"], ["vehicle.d_v", "finite"]),
    (["vehicle.theta_0=2"], ["vehicle.theta_0", "< 1.5708"]),
    (["controller.gains.kx_per_kg=nan"], ["controller.gains.kx_per_kg", "finite"]),
    (["sim.seed=-1"], ["sim.seed", ">= 0"]),
    (["sim.x0_offset=[0,nan,0]"], ["sim.x0_offset", "finite"]),
    (["sim.rate=0.01", "sim.duration=25"], ["sim.duration", "at least one control period"]),
    (["sim.duration=1e-4", "sim.transient=0"], ["sim.duration", "at least one control period"]),
    (["sim.rate=1e7"], ["sim.rate", "<= 100000"]),
    (["sim.dt_internal=1e-9"], ["sim.dt_internal", ">= 1e-06"]),
    (["sim.duration=1e5", "sim.rate=1e4"], ["sim.duration * sim.rate", "at most 1e+08"]),
    (["sim.duration=1e5", "sim.rate=1e3", "sim.dt_internal=1e-5"], ["sim.dt_internal", "sub-steps", "at most"]),
    (["sim.max_log_gb=0.001"], ["sim.log_every", "GB", "sim.max_log_gb"]),
    (["sim.max_position_error=nan"], ["sim.max_position_error", "finite"]),
    (["plant.fmu=@not_zip@"], ["plant.fmu", "not an FMU"]),
    (["plant.fmu=@truncated@"], ["plant.fmu", "not an FMU"]),
    (["plant.fmu=@empty_zip@"], ["plant.fmu", "unreadable FMU"]),
    (["plant.fmu=@dir@"], ["plant.fmu", "not a file"]),
    (["plant.fmu=/nonexistent/Q.fmu"], ["plant.fmu", "no such file"]),
    (["plugins=[no_such_module_xyz]"], ["plugins[0]", "no_such_module_xyz", "cannot import"]),
]


@pytest.mark.parametrize("overrides, words", CASES, ids=[" ".join(o) for o, _ in CASES])
def test_a_bad_input_fails_before_flight_naming_the_key(overrides, words, tmp_path):
    files = _files(tmp_path)
    for k, v in files.items():
        overrides = [o.replace(f"@{k}@", str(v)) for o in overrides]
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=overrides)
    with pytest.raises(ConfigError) as exc:
        qconfig.build(cfg)
    for w in words:
        assert w in str(exc.value), (w, str(exc.value))


def test_the_table_covers_every_numeric_field_with_a_declared_range():
    # the NaN rule is generic: every field declaring a range rejects NaN through check_fields
    from dataclasses import fields, replace

    from quadnn.config import GustConf, WindConf
    from quadnn.params import GeometricGains, NetworkParams, SimParams, Vehicle

    n = 0
    for obj, prefix in ((Vehicle(), "vehicle"), (GeometricGains(), "g"), (NetworkParams(), "n"), (SimParams(), "sim"),
                        (WindConf(), "wind"), (GustConf(), "gust")):  # fmt: skip
        for f in fields(obj):
            rng = f.metadata.get("range")
            if rng is None:
                continue
            bad = [float("nan")] * rng.length if rng.length else float("nan")
            with pytest.raises(ConfigError, match=rf"{prefix}\.{f.name} = .*must be"):
                from quadnn.ranges import check_fields

                check_fields(replace(obj, **{f.name: bad}), prefix)
            n += 1
    assert n >= 40
