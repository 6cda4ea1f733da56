"""Build ``QuadrotorWind.fmu`` (FMI 2.0, Model Exchange + Co-Simulation) from ``fmu/``.

    python fmu/build.py            # build into the cache unless it is there (prints the path)
    python fmu/build.py --out F    # build into F (e.g. build/QuadrotorWind.fmu to hand it on)
    python fmu/build.py --sanitize # also build the leak_check driver (AddressSanitizer/LeakSanitizer)

The default target is content-addressed: ``<quadnn cache>/fmu/<hash of the sources>/``
(:mod:`quadnn.cache`), so an installed package builds once per source version and never writes
into its own directory; ``python -m quadnn.fmu.build`` does the same from an installed package.

Compiles with the machine's gcc against the FMI headers shipped in the installed fmpy package
(``fmpy/c-code``) and packs ``binaries/linux64``, ``sources/`` (so an importer can rebuild it,
e.g. ``fmpy compile``) and ``modelDescription.xml`` into the archive.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
if __package__:  # quadnn.fmu, installed or mapped from the checkout
    from . import variables
else:  # python fmu/build.py
    sys.path.insert(0, str(HERE))
    import variables  # noqa: E402

# model.h is the physics, written once: quadrotor.c includes it on one lane and lanes.c on QW_LANES
SOURCES = [HERE / "src" / n for n in ("fmi2.c", "quadrotor.c", "lanes.c", "quadrotor.h", "model.h", "variables.h")]
SOURCES_3 = [*SOURCES, HERE / "src" / "fmi3.c", HERE / "src" / "variables3.h"]  # + fmi3_unsupported.c, generated
FMU_NAME = f"{variables.MODEL_IDENTIFIER}.fmu"
FMU_NAME_3 = f"{variables.MODEL_IDENTIFIER_3}.fmu"


def source_digest() -> str:
    """SHA-256 (first 16 hex digits) of everything the FMU is built from."""
    h = hashlib.sha256()
    for p in [*SOURCES_3, HERE / "modelDescription.xml", HERE / "modelDescription3.xml", Path(__file__)]:
        h.update(p.name.encode() + b"\0" + p.read_bytes())
    return h.hexdigest()[:16]


def compiler() -> str:
    """The C compiler's path and ``gcc -dumpfullversion -dumpmachine``: which compiler builds the FMU."""
    gcc = shutil.which(os.environ.get("CC", "gcc"))
    if gcc is None:
        raise RuntimeError("gcc not found: install a C compiler (apt-get install gcc)")
    out = subprocess.run([gcc, "-dumpfullversion", "-dumpmachine"], capture_output=True, text=True, check=False)
    return f"{Path(gcc).name} {' '.join(out.stdout.split())}"


_BUILD_DIGEST: str | None = None


def build_digest() -> str:
    """SHA-256 (16 hex digits) of what a build of the FMU is a function of: its sources
    (:func:`source_digest`), the compiler flags and the compiler. Two builds with the same digest
    give byte-identical ``.fmu`` files (:func:`_pack`, ``-ffile-prefix-map``), so this, not the
    archive's hash, is what a job's identity records."""
    global _BUILD_DIGEST
    if _BUILD_DIGEST is None:
        blob = "\0".join([source_digest(), *CFLAGS, compiler()]).encode()
        _BUILD_DIGEST = hashlib.sha256(blob).hexdigest()[:16]
    return _BUILD_DIGEST


def cache_dir() -> Path:
    """:func:`quadnn.cache.cache_root` (this script also runs from a checkout without quadnn installed)."""
    try:
        from quadnn.cache import cache_root
    except ImportError:
        import platformdirs

        return Path(os.environ.get("QUADNN_CACHE") or platformdirs.user_cache_dir("quadnn"))
    return cache_root()


def default_target() -> Path:
    """``<cache>/fmu/<source digest>/QuadrotorWind.fmu``."""
    return cache_dir() / "fmu" / source_digest() / FMU_NAME


# -O3: the lane kernel (src/lanes.c) is vectorised across vehicles; -std=c99 keeps -ffp-contract=off
# (no fused multiply-add), so every lane rounds as the scalar step does; -fno-math-errno lets sqrt be one
# instruction (errno is never read) and -fno-trapping-math lets a lane compute both sides of a select
# (the FP exception flags are never read); neither changes a computed value
CFLAGS = ["-O3", "-fno-math-errno", "-fno-trapping-math", "-fPIC", "-std=c99", "-ffp-contract=off",
          "-D_DEFAULT_SOURCE", "-Wall", "-Wextra", "-Werror"]  # fmt: skip


def fmi_include_dir() -> Path:
    """The FMI headers of the installed fmpy package."""
    import fmpy

    path = Path(fmpy.__file__).parent / "c-code"
    if not (path / "fmi2Functions.h").exists():
        raise FileNotFoundError(f"FMI 2.0 headers not found in {path}; is fmpy installed?")
    return path


def inputs() -> list[Path]:
    return [*SOURCES_3, HERE / "modelDescription.xml", HERE / "modelDescription3.xml", HERE / "variables.py",
            Path(__file__)]  # fmt: skip


def is_stale(target: Path) -> bool:
    """True when the FMU is missing or older than any of its sources."""
    if not target.exists():
        return True
    built = target.stat().st_mtime
    return any(p.stat().st_mtime > built for p in inputs())


def _compile(out: Path, extra: list[str], sources: list[Path], shared: bool = True) -> None:
    gcc = shutil.which(os.environ.get("CC", "gcc"))
    if gcc is None:
        raise RuntimeError("gcc not found: install a C compiler (apt-get install gcc)")
    # no build paths in the binary: the checkout's, fmpy's and the staging directory's prefixes are mapped
    prefixes = [f"-ffile-prefix-map={d}=." for d in {HERE, fmi_include_dir(), *(s.parent for s in sources)}]
    cmd = [gcc, *CFLAGS, *sorted(prefixes), *extra, f"-I{HERE / 'src'}", f"-I{fmi_include_dir()}"]
    cmd += ["-shared"] if shared else []
    cmd += [*map(str, sources), "-o", str(out), "-lm"]
    subprocess.run(cmd, check=True)


def build(target: Path | None = None) -> Path:
    """Compile the shared library and pack the FMU (default :func:`default_target`); returns its path."""
    variables.main([])  # regenerate modelDescription.xml and variables.h if the table changed
    target = target or default_target()
    target.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        stage = Path(tmp)
        (stage / "binaries" / "linux64").mkdir(parents=True)
        (stage / "sources").mkdir()
        so = stage / "binaries" / "linux64" / f"{variables.MODEL_IDENTIFIER}.so"
        _compile(so, [], [s for s in SOURCES if s.suffix == ".c"])
        for s in SOURCES:
            shutil.copy2(s, stage / "sources" / s.name)
        shutil.copy2(HERE / "modelDescription.xml", stage / "modelDescription.xml")
        _pack(stage, target)
    return target


IMPLEMENTED_3 = "fmi3.c"


def unsupported_fmi3(implemented: str) -> str:
    """C definitions, returning fmi3Error with a message, of every FMI 3.0 function the model does not
    implement: each function type of fmpy's ``fmi3FunctionTypes.h`` not defined in ``implemented``."""
    import re

    header = (fmi_include_dir() / "fmi3FunctionTypes.h").read_text()
    header = re.sub(r"/\*.*?\*/", "", header, flags=re.S)
    out = ["/* Generated by fmu/build.py from the FMI 3.0 header -- do not edit. */", '#include "fmi3Functions.h"',
           "fmi3Status qw3_unsupported(fmi3Instance instance, const char *fn);", ""]  # fmt: skip
    pattern = r"typedef\s+(fmi3Status|fmi3Instance)\s+(fmi3\w+)TYPE\s*\(([^;]*?)\);"
    for ret, name, args in re.findall(pattern, header, flags=re.S):
        if re.search(rf"\b{name}\s*\(", implemented):
            continue
        params = [" ".join(a.split()) for a in args.split(",")]
        names = [re.sub(r"\[\]$", "", p.split()[-1]).lstrip("*") for p in params]
        if ret == "fmi3Instance":  # an interface the model does not have (scheduled execution)
            body, result = "".join(f"(void){n}; " for n in names), "NULL"
        else:
            body, result = "".join(f"(void){n}; " for n in names[1:]), f'qw3_unsupported({names[0]}, "{name}")'
        out.append(f"{ret} {name}({', '.join(params)}) {{ {body}return {result}; }}")
    return "\n".join(out) + "\n"


def build_3(target: Path | None = None) -> Path:
    """The FMI 3.0 FMU (``QuadrotorWind3.fmu``, arrays, ME + CS), beside the 2.0 one in the cache."""
    variables.main([])
    target = target or default_target().with_name(FMU_NAME_3)
    target.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        stage = Path(tmp)
        (stage / "binaries" / "x86_64-linux").mkdir(parents=True)
        (stage / "sources").mkdir()
        stubs = stage / "sources" / "fmi3_unsupported.c"
        stubs.write_text(unsupported_fmi3((HERE / "src" / IMPLEMENTED_3).read_text()))
        for s in SOURCES_3:
            shutil.copy2(s, stage / "sources" / s.name)
        so = stage / "binaries" / "x86_64-linux" / f"{variables.MODEL_IDENTIFIER_3}.so"
        _compile(so, [], [s for s in SOURCES_3 if s.suffix == ".c"] + [stubs])
        c_files = "".join(f'      <SourceFile name="{p.name}"/>\n' for p in [*SOURCES_3, stubs] if p.suffix == ".c")
        (stage / "sources" / "buildDescription.xml").write_text(
            '<?xml version="1.0" encoding="UTF-8"?>\n<fmiBuildDescription fmiVersion="3.0">\n'
            f'  <BuildConfiguration modelIdentifier="{variables.MODEL_IDENTIFIER_3}">\n'
            f'    <SourceFileSet language="C99">\n{c_files}    </SourceFileSet>\n'
            "  </BuildConfiguration>\n</fmiBuildDescription>\n"
        )
        shutil.copy2(HERE / "modelDescription3.xml", stage / "modelDescription.xml")
        _pack(stage, target)
    return target


#: the time stamp of every archive member (the zip format's earliest), so that two builds of the same
#: sources are byte-identical (tests/test_fmu_package.py)
ZIP_EPOCH = (1980, 1, 1, 0, 0, 0)


def _pack(stage: Path, target: Path) -> None:
    """Zip ``stage`` into ``target`` reproducibly: members in sorted order, fixed time stamps and
    permissions (0644, 0755 for the binaries), fixed compression level."""
    partial = target.with_name(f".{target.name}.{os.getpid()}.part")
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as zf:
        for path in sorted(stage.rglob("*")):
            if path.is_file():
                info = zipfile.ZipInfo(path.relative_to(stage).as_posix(), date_time=ZIP_EPOCH)
                info.compress_type = zipfile.ZIP_DEFLATED
                info.create_system = 3  # Unix, so the permissions below are read
                info.external_attr = (0o100755 if path.suffix == ".so" else 0o100644) << 16
                zf.writestr(info, path.read_bytes(), compresslevel=9)
    partial.replace(target)  # atomic: a concurrent reader never sees half an archive


#: the model's sources the sanitizer drivers link, the lane kernel replaced by its stand-in (why: fmu/tests/no_lanes.c)
SANITIZED_MODEL = (HERE / "src" / "fmi2.c", HERE / "src" / "quadrotor.c", HERE / "tests" / "no_lanes.c")


def build_leak_check() -> Path:
    """A C driver that runs instantiate/reset/terminate cycles under AddressSanitizer."""
    out = cache_dir() / "leak_check" / source_digest() / "leak_check"
    out.parent.mkdir(parents=True, exist_ok=True)
    _compile(
        out,
        ["-g", "-fsanitize=address", "-fno-omit-frame-pointer"],
        [HERE / "tests" / "leak_check.c", *SANITIZED_MODEL],
        shared=False,
    )
    return out


def build_state_fuzz() -> Path:
    """A C driver that fuzzes fmi2DeSerializeFMUstate under AddressSanitizer (tests/state_fuzz.c)."""
    out = cache_dir() / "state_fuzz" / source_digest() / "state_fuzz"
    out.parent.mkdir(parents=True, exist_ok=True)
    _compile(
        out,
        ["-g", "-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-fno-omit-frame-pointer"],
        [HERE / "tests" / "state_fuzz.c", *SANITIZED_MODEL],
        shared=False,
    )
    return out


def build_driver(out: Path, driver: Path) -> Path:
    """A C program ``driver`` linked with the model (src/quadrotor.c, src/lanes.c), built with the
    FMU's flags: tests/sincos_ulp.c, benchmarks/lanes_kernel.c."""
    _compile(out, [], [driver, HERE / "src" / "quadrotor.c", HERE / "src" / "lanes.c"], shared=False)
    return out


def ensure_built(target: Path | None = None) -> Path:
    """Build the FMU if it is missing or older than its sources (default target: the cache)."""
    target = target or default_target()
    return build(target) if is_stale(target) else target


def ensure_built_3(target: Path | None = None) -> Path:
    """The FMI 3.0 FMU, built if missing or stale (default: beside the 2.0 one in the cache)."""
    target = target or default_target().with_name(FMU_NAME_3)
    return build_3(target) if is_stale(target) else target


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--force", action="store_true", help="rebuild even if up to date")
    ap.add_argument("--out", type=Path, help="where to write the .fmu (default: the cache)")
    ap.add_argument("--sanitize", action="store_true", help="also build the leak_check driver")
    ap.add_argument("--fmi3", action="store_true", help="build the FMI 3.0 FMU (QuadrotorWind3.fmu) instead")
    args = ap.parse_args()
    if args.fmi3:
        path = build_3(args.out) if args.force else ensure_built_3(args.out)
    else:
        path = build(args.out) if args.force else ensure_built(args.out)
    print(f"built {path}" if path.exists() else "failed")
    if args.sanitize:
        print(f"built {build_leak_check()}")
        print(f"built {build_state_fuzz()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
