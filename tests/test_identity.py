"""A result is reused only when every input it came from is the same (docs/reliability.md).

Plug-ins and the user modules they import, data files, the FMU's build inputs: each is in the job's
identity; outputs are verified as a set; exit codes say when a sweep lost jobs.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

import pandas as pd
import pytest
import yaml

from quadnn import plugins
from quadnn.params import ConfigError
from quadnn.plant import package_fmu_target
from quadnn.registry import DuplicateError, Registry

ROOT = Path(__file__).resolve().parent.parent
FLY = ROOT / "experiments" / "fly.py"
COLLECT = ROOT / "experiments" / "collect.py"
QUICK = ["experiment=smoke", "sim.duration=0.2", "sim.transient=0.1", "wind=none", "controller=geometric"]
#: the jobs of a sweep one after another in the fly.py process (Hydra's basic launcher): what these
#: tests check is the job's identity and resume, not the launcher; joblib's workers would add two
#: ~7 s interpreter start-ups to each of the ~12 commands (tests/test_sweeps.py and test_plugins.py
#: fly the joblib launcher itself)
LAUNCHER = "hydra/launcher=basic"


def _sha(p: Path) -> str:
    return hashlib.sha256(p.read_bytes()).hexdigest()


# ------------------------------------------------------------------ plug-ins in the identity


def test_a_plugin_file_digest_covers_the_user_modules_it_imports_and_not_the_environment(tmp_path, monkeypatch):
    helper = tmp_path / "myhelpers_idt.py"
    helper.write_text("GAIN = 2.0\n")
    late = tmp_path / "mylate_idt.py"  # imported before the plug-in: found through the plug-in's globals
    late.write_text("def f():\n    return 1\n")
    plug = tmp_path / "myplug_idt.py"
    plug.write_text("import numpy\nimport quadnn.wind\nimport myhelpers_idt\nfrom mylate_idt import f\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import mylate_idt  # noqa: F401

    d = plugins.digests([str(plug)])[str(plug)]
    assert d == {str(p.resolve()): _sha(p) for p in sorted([helper, late, plug])}  # numpy, quadnn: environment


def test_a_module_plugin_on_sys_path_is_hashed_by_content(tmp_path, monkeypatch):
    pkg = tmp_path / "userpkg_idt"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "winds.py").write_text("X = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    d = plugins.digests(["userpkg_idt.winds"])["userpkg_idt.winds"]
    assert d[str((pkg / "winds.py").resolve())] == _sha(pkg / "winds.py")


def test_a_plugin_that_exits_or_raises_is_a_failed_build_with_its_message(tmp_path):
    bye = tmp_path / "bye_idt.py"
    bye.write_text("import sys\nsys.exit(0)\n")
    with pytest.raises(ConfigError, match=r"plugins\[0\] = .*bye_idt\.py.*raised SystemExit: 0"):
        plugins.import_plugins([str(bye)])
    boom = tmp_path / "boom_idt.py"
    boom.write_text("raise RuntimeError('no licence')\n")
    with pytest.raises(ConfigError, match=r"plugins\[1\] = .*RuntimeError: no licence"):
        plugins.import_plugins(["json", str(boom)])


# ------------------------------------------------------------------ registries


def test_registries_refuse_a_duplicate_naming_both_definitions_unless_replace():
    table = Registry("thing")

    @table.register("a")
    def first() -> int:
        return 1

    def second() -> int:
        return 2

    with pytest.raises(DuplicateError, match=r"thing 'a' is already registered by .*first .*second"):
        table.register("a")(second)
    with pytest.raises(DuplicateError):
        table["a"] = second  # item assignment goes through the same check
    table.register("a", replace=True)(second)
    assert table["a"] is second
    table.register("a")(second)  # the same definition again (a reloaded module) is no duplicate


def test_a_plugin_registering_a_builtin_name_fails_unless_it_says_replace(tmp_path):
    from quadnn.wind import WIND_MODELS, Constant

    clash = tmp_path / "clash_idt.py"
    clash.write_text(
        "from quadnn.wind import WindModel, register\n@register('constant')\nclass C(WindModel):\n    pass\n"
    )
    with pytest.raises(
        ConfigError, match=r"wind kind 'constant' is already registered by quadnn\.wind\.simple\.Constant"
    ):
        plugins.import_plugins([str(clash)])
    assert WIND_MODELS["constant"] is Constant


# ------------------------------------------------------------------ data files


def test_a_csv_wind_reports_its_content_hash_and_files_are_bounded(tmp_path):
    from quadnn.wind import CSVProfile

    f = tmp_path / "w.csv"
    f.write_text("t,vw_1,vw_2,vw_3\n0,1,0,0\n1,2,0,0\n")
    assert CSVProfile(str(f)).data_files() == {str(f.resolve()): _sha(f)}
    f.write_text("t,vw_1,vw_2,vw_3\n0,1,0,0\n1,3,0,0\n")  # same name and size, new content
    assert CSVProfile(str(f)).data_files() == {str(f.resolve()): _sha(f)}
    with pytest.raises(ValueError, match="not a regular file"):
        CSVProfile("/dev/zero")
    with pytest.raises(ValueError, match="not a regular file"):
        CSVProfile(str(tmp_path))
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="not a regular file"):  # opening does not wait for a writer
        CSVProfile(str(fifo))
    # 17 + 8 + 8 = 33 bytes against a limit of 30 bytes (3e-5 MB)
    with pytest.raises(ValueError, match=r"33 bytes, more than the limit of 3e-05 MB \(raise max_mb\)"):
        CSVProfile(str(f), max_mb=3e-5)
    with pytest.raises(ValueError, match="max_mb = 0"):
        CSVProfile(str(f), max_mb=0)


def test_a_csv_window_equals_its_calls():
    import numpy as np

    from quadnn.wind import CSVProfile, wind_window

    sample = CSVProfile("wind_profile.csv").sampler(0.002, [np.random.default_rng(0)] * 2)
    ts = np.arange(0, 4000) * 0.002
    np.testing.assert_array_equal(wind_window(sample, ts), np.stack([sample(float(t)) for t in ts]))


# ------------------------------------------------------------------ the FMU


@pytest.mark.slow  # one FMU build, ~17 s
def test_two_fmu_builds_from_two_directories_are_byte_identical(tmp_path, fmu_path):
    # a: the session's FMU, built from this checkout's fmu/ into the cache (the package's own build);
    # b: fmu/build.py run from a copy of fmu/ elsewhere, into a file
    copy = tmp_path / "elsewhere" / "fmu"
    shutil.copytree(ROOT / "fmu", copy, ignore=shutil.ignore_patterns("__pycache__"))
    a, b = tmp_path / "a.fmu", tmp_path / "b.fmu"
    builds = [(copy, b)]
    if fmu_path == package_fmu_target(2):
        shutil.copy(fmu_path, a)
    else:  # $QUADNN_FMU names another FMU: build this checkout's too
        builds.append((ROOT / "fmu", a))
    for src, out in builds:
        subprocess.run([sys.executable, str(src / "build.py"), "--force", "--out", str(out)], check=True,
                       capture_output=True)  # fmt: skip
    assert a.read_bytes() == b.read_bytes()
    with zipfile.ZipFile(a) as z:
        assert {i.date_time for i in z.infolist()} == {(1980, 1, 1, 0, 0, 0)}
        assert b"/elsewhere/" not in z.read("binaries/linux64/QuadrotorWind.so")
        assert str(ROOT).encode() not in z.read("binaries/linux64/QuadrotorWind.so")


def test_the_fmu_identity_is_its_build_inputs_not_the_archive(tmp_path, monkeypatch):
    from quadnn.config import PlantSpec
    from quadnn.fmu import build
    from quadnn.identity import fmu_identity

    monkeypatch.delenv("QUADNN_FMU", raising=False)
    ident = fmu_identity(PlantSpec(None, {}))
    assert ident == f"build:fmi2:{build.build_digest()}"
    given = tmp_path / "given.fmu"
    shutil.copy(PlantSpec(None, {}).path(), given)
    assert fmu_identity(PlantSpec(str(given), {})) == f"file:{_sha(given)}"
    monkeypatch.setenv("QUADNN_FMU", str(given))  # flown instead of the FMI 2.0 build, by its content
    assert fmu_identity(PlantSpec(None, {})) == f"file:{_sha(given)}"
    assert fmu_identity(PlantSpec(None, {}, 3)) == f"build:fmi3:{build.build_digest()}"  # FMI 3.0: still the build


def _blob_with(blob: bytes, vr: int, value: float) -> bytes:
    import struct

    b = bytearray(blob)
    struct.pack_into("<d", b, 8 + 72 + 8 * vr, value)  # Plant's time, then magic, GUID, mode, the reals
    return bytes(b)


@pytest.mark.parametrize(
    ("vr", "value", "message"),
    [
        (0, -1.0, "m = -1 must be > 0"),  # VR_m = 0 (fmu/src/variables.h)
        (0, float("nan"), "m = nan is not finite"),
        (71, 5.0, r"R_11..R_33 is not a rotation \(\|\|R\^T R - I\|\| = 24"),  # VR_R_11 = 71; (25 - 1)
        (18, 1e300, r"max_substeps = 1e\+300 is outside \[1, 1e\+12\]"),  # VR_max_substeps = 18
    ],
)
def test_a_tampered_fmu_state_is_refused_naming_the_value(plant, vr, value, message):
    from quadnn.plant import PlantError

    blob = plant.snapshot()
    plant.restore(blob)
    with pytest.raises(PlantError, match=r"fmi2DeSerializeFMUstate: invalid state: " + message):
        plant.restore(_blob_with(blob, vr, value))


def test_a_tiny_dt_internal_in_a_state_refuses_the_step_instead_of_overflowing(plant):
    import numpy as np

    from quadnn.plant import PlantError

    plant.restore(_blob_with(plant.snapshot(), 17, 1e-300))  # VR_dt_internal = 17: in range (> 0)
    with pytest.raises(PlantError, match=r"needs 2e\+297 internal steps"):
        plant.step(np.full(4, 880.76), np.zeros(3), 0.002)


@pytest.mark.slow
def test_the_state_deserialiser_survives_fuzzing_under_address_sanitizer():
    sys.path.insert(0, str(ROOT / "fmu"))
    import build

    exe = build.build_state_fuzz()  # gcc with libasan and libubsan (Debian's gcc ships them)
    env = {**os.environ, "ASAN_OPTIONS": "detect_leaks=1:halt_on_error=1", "UBSAN_OPTIONS": "halt_on_error=1"}
    for seed in ("1", "2", "3"):
        run = subprocess.run([str(exe), "20000", seed], capture_output=True, text=True, env=env, timeout=300)
        assert run.returncode == 0, run.stderr[-3000:]
        assert "Sanitizer" not in run.stderr and "runtime error" not in run.stderr
        refused, accepted = (int(run.stdout.split()[i]) for i in (2, 4))  # "N cases: R refused, A accepted, ..."
        assert refused > 1000 and accepted > 1000  # both sides of the check were exercised


# ------------------------------------------------------------------ sweeps end to end


def _fly(*args: str, cwd: Path, env: dict | None = None, rc: int = 0) -> subprocess.CompletedProcess:
    env = {**os.environ, "HYDRA_FULL_ERROR": "0", **(env or {})}
    r = subprocess.run([sys.executable, str(FLY), *args], cwd=cwd, env=env, capture_output=True, text=True)
    assert r.returncode == rc, r.stderr[-3000:]
    return r


def _ran(sweep: Path) -> list[int]:
    """The jobs that flew in the last run of the sweep (the others logged that they skipped)."""
    out = []
    for d in sorted(p for p in sweep.iterdir() if p.name.isdigit()):
        log = (d / "fly.log").read_text().split("skipping")
        if "finished in" in log[-1]:
            out.append(int(d.name))
    return out


@pytest.mark.slow
def test_editing_a_plugin_its_helper_or_a_csv_reruns_exactly_the_jobs_that_read_them(tmp_path):
    helper = tmp_path / "helper_e2e.py"
    helper.write_text("SCALE = 1.0\n")
    plug = tmp_path / "plug_e2e.py"
    plug.write_text(
        textwrap.dedent("""
        import numpy as np
        from helper_e2e import SCALE
        from quadnn.wind import WindModel, register

        @register("scaled")
        class Scaled(WindModel):
            def __init__(self, speed: float) -> None:
                self.speed = speed

            def sampler(self, dt, rngs):
                return lambda t: np.tile([SCALE * self.speed, 0.0, 0.0], (len(rngs), 1))
    """)
    )
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    for f in (a, b):
        f.write_text("t,vw_1,vw_2,vw_3\n0,1,0,0\n10,1,0,0\n")
    sweep = tmp_path / "sweep"
    env = {"PYTHONPATH": f"{tmp_path}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    extra = ",".join(f"[{{kind: scaled, speed: 1.0}},{{kind: csv, path: {f}}}]" for f in (a, b))  # a sweep of two
    args = [
        "-m",
        *QUICK,
        f"plugins=[{plug}]",
        f"+wind.extra={extra}",
        LAUNCHER,
        f"hydra.sweep.dir={sweep}",
    ]
    _fly(*args, cwd=tmp_path, env=env)
    assert _ran(sweep) == [0, 1]
    _fly(*args, cwd=tmp_path, env=env)  # the same command twice: everything skipped
    assert _ran(sweep) == []
    a.write_text("t,vw_1,vw_2,vw_3\n0,2,0,0\n10,2,0,0\n")  # one job's data file
    _fly(*args, cwd=tmp_path, env=env)
    assert _ran(sweep) == [0]
    helper.write_text("SCALE = 2.0\n")  # a module the plug-in imports: both jobs
    _fly(*args, cwd=tmp_path, env=env)
    assert _ran(sweep) == [0, 1]
    ts = pd.read_parquet(sweep / "1" / "timeseries.parquet")
    assert (ts.vw_1 == 3.0).all()  # 2 x 1.0 from the plug-in + 1.0 from b.csv: the new code ran
    plug.write_text(plug.read_text() + "\n# edited\n")  # the plug-in file itself: both jobs
    _fly(*args, cwd=tmp_path, env=env)
    assert _ran(sweep) == [0, 1]


@pytest.mark.slow
def test_a_new_cache_and_a_rebuilt_fmu_rerun_nothing(tmp_path):
    sweep = tmp_path / "sweep"
    args = ["-m", *QUICK, "sim.seed=0,1", LAUNCHER, f"hydra.sweep.dir={sweep}"]
    _fly(*args, cwd=tmp_path)  # the session's cache (its FMU built already)
    _fly(*args, cwd=tmp_path, env={"QUADNN_CACHE": str(tmp_path / "cache2")})  # another node's cache: FMU rebuilt
    assert _ran(sweep) == []
    assert (tmp_path / "cache2" / "fmu").is_dir()  # it was: the second run built its own FMU


@pytest.mark.slow
def test_outputs_are_verified_as_a_set_and_a_failed_rebuild_sets_the_old_ones_aside(tmp_path):
    sweep = tmp_path / "sweep"
    plug = tmp_path / "movable_e2e.py"
    plug.write_text("X = 1\n")
    args = ["-m", *QUICK, "sim.seed=0,1,2", f"plugins=[{plug}]", LAUNCHER, f"hydra.sweep.dir={sweep}"]
    _fly(*args, cwd=tmp_path)
    ts0 = sweep / "0" / "timeseries.parquet"
    ts0.write_bytes(ts0.read_bytes()[: ts0.stat().st_size // 2])  # truncated
    (sweep / "1" / "timeseries.parquet").unlink()  # deleted
    c = subprocess.run([sys.executable, str(COLLECT), str(sweep)], capture_output=True, text=True)
    assert c.returncode == 1 and "corrupt" in c.stdout and "--allow-failed" in c.stderr
    res = pd.read_parquet(sweep / "results.parquet").set_index("job")
    assert list(res["status"]) == ["corrupt", "corrupt", "ok"]
    assert "0/timeseries.parquet: unreadable" in res.loc[0, "reason"]
    assert "1/timeseries.parquet: missing or empty" in res.loc[1, "reason"]
    assert subprocess.run([sys.executable, str(COLLECT), "--allow-failed", str(sweep)]).returncode == 0
    _fly(*args, cwd=tmp_path)  # the same command reruns exactly the two
    assert _ran(sweep) == [0, 1]
    good = pd.read_parquet(sweep / "2" / "summary.parquet").iloc[0]
    plug.rename(tmp_path / "moved_away.py")  # the rebuild fails: every job a failed row, exit 1
    r = _fly(*args, cwd=tmp_path, rc=1)
    assert "3 of 3 jobs are {'failed': 3}" in r.stderr
    new = pd.read_parquet(sweep / "2" / "summary.parquet").iloc[0]
    assert new["status"] == "failed" and not (sweep / "2" / "timeseries.parquet").exists()  # never mixed
    kept = pd.read_parquet(sweep / "2" / ".previous" / "summary.parquet").iloc[0]
    assert kept["job_id"] == good["job_id"] and (sweep / "2" / ".previous" / "timeseries.parquet").is_file()
    assert "could not be built" in (sweep / "2" / ".previous" / "why.txt").read_text()
    _fly("--allow-failed", *args, cwd=tmp_path)  # told to, it exits 0 all the same
    # and that second failed rerun did not replace the flown results kept in .previous/ (quadnn.outputs.set_aside)
    kept = pd.read_parquet(sweep / "2" / ".previous" / "summary.parquet").iloc[0]
    assert kept["job_id"] == good["job_id"] and (sweep / "2" / ".previous" / "timeseries.parquet").is_file()


@pytest.mark.slow  # two processes
def test_collect_refuses_an_empty_or_non_sweep_directory_and_writes_nothing(tmp_path):
    (tmp_path / "empty").mkdir()
    (tmp_path / "other" / "sub").mkdir(parents=True)
    for d in ("empty", "other"):
        c = subprocess.run([sys.executable, str(COLLECT), str(tmp_path / d)], capture_output=True, text=True)
        assert c.returncode == 2 and "is not a sweep directory" in c.stderr, c.stderr
        assert not (tmp_path / d / "results.parquet").exists()


# ------------------------------------------------------------------ bounds before flight


@pytest.mark.parametrize(
    ("overrides", "words"),
    [
        (["+wind.extra=[{kind: constant, velocity: [1e6, 0, 0]}]"], ["wind at t = 0 s", "outside the FMU's bound"]),
        (
            [
                "wind.speed=100",
                "++wind.gust={amplitude: [99, 0, 0], start: 0.05, duration: 0.1}",
                "+wind.extra=[{kind: constant, velocity: [5, 0, 0]}]",
            ],
            ["wind at t = 0.", "outside the FMU's bound of +-200"],
        ),  # fmt: skip
        (["vehicle.m=1e-9"], ["vehicle.m = 1e-09 kg", "times the weight", "at most 100"]),
        (["vehicle.m=40"], ["vehicle.m = 40 kg needs", "to hover, outside vehicle.omega_min..omega_max"]),
        (["+wind.extra=[{kind: csv, path: /dev/zero}]"], ["wind.extra[0]", "/dev/zero: not a regular file"]),
        (["+unknown.key=1"], ["unknown: no such key", "allowed under the top level"]),
        (["+vehicle.mass=1"], ["vehicle.mass: no such key", "allowed under vehicle", "'m'"]),
    ],
)
def test_inputs_outside_what_the_plant_accepts_never_fly(overrides, words, tmp_path):
    from hydra import compose, initialize_config_dir

    from quadnn import config as qconfig
    from quadnn.conf import CONF_DIR

    qconfig.register()
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF_DIR)):
        cfg = compose("config", overrides=["experiment=smoke", *overrides])
    with pytest.raises(ConfigError) as e:
        qconfig.build(cfg)
    for w in words:
        assert w in str(e.value), str(e.value)


def test_the_wind_probe_covers_the_whole_flight_not_its_start():
    from quadnn.config import _probe_wind
    from quadnn.wind import Gust

    late = Gust([250.0, 0.0, 0.0], start=20.0, duration=2.0)  # past the old probe's first 4096 periods (8.2 s)
    with pytest.raises(ConfigError, match=r"wind at t = 20\.\d+ s"):
        _probe_wind(late, 0.002, 25.0)
    _probe_wind(late, 0.002, 19.0)  # a flight that ends before it is fine


@pytest.mark.slow
def test_a_multirun_summary_lists_its_outputs(tmp_path):
    sweep = tmp_path / "s"
    _fly("-m", *QUICK, "figures=true", LAUNCHER, f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    row = pd.read_parquet(sweep / "0" / "summary.parquet").iloc[0]
    outputs = list(row["outputs"])
    assert outputs[:2] == ["summary.parquet", "timeseries.parquet"] and any(o.endswith(".png") for o in outputs)
    ts = pd.read_parquet(sweep / "0" / "timeseries.parquet")
    assert row["timeseries_rows"] == len(ts) and row["timeseries_vehicles"] == 1
    assert yaml.safe_load((sweep / "multirun.yaml").read_text())


@pytest.mark.slow
def test_editing_a_module_plugin_on_sys_path_reruns_exactly_the_job_that_names_it(tmp_path):
    for name in ("modplug_a", "modplug_b"):
        (tmp_path / f"{name}.py").write_text("X = 1\n")
    sweep = tmp_path / "sweep"
    env = {"PYTHONPATH": f"{tmp_path}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    args = ["-m", *QUICK, "plugins=[modplug_a],[modplug_b]", LAUNCHER, f"hydra.sweep.dir={sweep}"]
    _fly(*args, cwd=tmp_path, env=env)
    assert _ran(sweep) == [0, 1]
    (tmp_path / "modplug_b.py").write_text("X = 2\n")  # imported by name from sys.path, by job 1 only
    _fly(*args, cwd=tmp_path, env=env)
    assert _ran(sweep) == [1]
