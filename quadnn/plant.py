"""The plant: the QuadrotorWind FMU (Co-Simulation) driven through fmpy.

A thin layer over fmpy's ``FMU2Slave`` for the simulation loop: value references are resolved
once by name, one instance is reused across runs with ``reset()``, each ``step`` sets all
inputs in one ``fmi2SetReal``, advances with one ``fmi2DoStep`` and reads all outputs with one
``fmi2GetReal`` into a preallocated array (no per-step allocation), and a context manager
always frees the instance. The FMU is built from its sources (``quadnn.fmu``, the checkout's
``fmu/``) into the per-user cache on first use. Names and order of inputs and outputs come from
:mod:`quadnn.layout`, generated from ``fmu/variables.py``.
"""

from __future__ import annotations

import contextlib
import copy
import ctypes
import os
import shutil
import struct
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi3 import FMU3Slave

from quadnn import cache, layout
from quadnn._layout_names import ARRAYS_3
from quadnn.fmu import build as builder
from quadnn.locking import locked

#: Outputs read every step, in this order (``Plant.out``), and the inputs (quadnn.layout).
STATE_NAMES = layout.STATES
DIAGNOSTIC_NAMES = layout.DIAGNOSTICS
OUTPUT_NAMES = layout.READ  # the outputs and the rates the sensors read
INPUT_NAMES = layout.INPUTS


class PlantError(RuntimeError):
    """An FMI call failed; the message carries the FMU's own log lines.

    ``vehicles`` lists the failing instances of a :class:`BatchPlant` (empty for one plant).
    """

    def __init__(self, message: str, vehicles: Sequence[int] = ()) -> None:
        super().__init__(message)
        self.vehicles = list(vehicles)


def package_fmu_target(fmi: int = 2) -> Path:
    """Where the package's FMU (FMI 2.0 or 3.0) is built in the cache: ``<cache>/fmu/<source digest>/``."""

    return builder.default_target() if fmi == 2 else builder.default_target().with_name(builder.FMU_NAME_3)


def default_fmu_path(fmi: int = 2) -> Path:
    """``$QUADNN_FMU`` if set (FMI 2.0 only), else the FMU built from the package's sources into the
    cache: ``QuadrotorWind.fmu`` (``fmi=2``) or ``QuadrotorWind3.fmu`` (``fmi=3``, the FMI 3.0 one).

    The cached FMU's directory is named by the hash of its sources, so a changed source builds
    a new one; a file lock serialises the build, so parallel sweep jobs build it once; the file
    is loaded only if it matches the hash recorded when it was built (:mod:`quadnn.cache`).
    """
    if os.environ.get("QUADNN_FMU") and fmi == 2:
        return Path(os.environ["QUADNN_FMU"])

    target = package_fmu_target(fmi)
    cache.private_dir(*target.parent.relative_to(cache.cache_root()).parts)  # refused unless private
    if cache.verified(target):
        return target
    with locked(target.parent / ".build.lock"):
        if not cache.verified(target):  # a file without a matching record is rebuilt, never loaded
            (builder.build if fmi == 2 else builder.build_3)(target)
            cache.record(target)
    return target


def open_fmu(path: Path, unzip: bool = True) -> tuple[Any, str]:
    """The model description of the FMU at ``path`` and the directory it is unpacked into (``""``
    when ``unzip`` is false). An FMU in quadnn's cache is read through :func:`quadnn.cache.trusted`,
    so what is unpacked and loaded is the archive that matched its build record; an FMU given by
    the user is read as it is."""

    inside = Path(os.path.abspath(path)).is_relative_to(Path(os.path.abspath(cache.cache_root())))
    with cache.trusted(path) if inside else contextlib.nullcontext(str(path)) as p:
        return read_model_description(p), (extract(p) if unzip else "")


_LIBC = ctypes.CDLL(None)
_LIBC.calloc.restype = ctypes.c_void_p  # the default int return type would truncate the pointer
_LIBC.calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
_LIBC.free.restype = None
_LIBC.free.argtypes = [ctypes.c_void_p]


class Plant:
    """One Co-Simulation instance of the QuadrotorWind FMU.

    Parameters
    ----------
    fmu_path:
        The ``.fmu`` file; default :func:`default_fmu_path`.
    params:
        FMU parameter values by name (e.g. ``{"m": 4.34, "dt_internal": 1e-3}``), applied at
        every :meth:`reset` unless overridden there.
    """

    def __init__(
        self,
        fmu_path: str | os.PathLike | None = None,
        params: Mapping[str, float] | None = None,
        instance_name: str = "quadrotor",
        unzip_dir: str | os.PathLike | None = None,
        model_description: Any = None,
        template: Plant | None = None,
    ) -> None:
        path = Path(fmu_path) if fmu_path is not None else default_fmu_path()
        self._owns_unzip = unzip_dir is None
        if unzip_dir is None or model_description is None:
            md, unzip = open_fmu(path, unzip=unzip_dir is None)
        self.model_description = model_description or md
        self.unzip_dir = str(unzip_dir) if unzip_dir is not None else unzip
        self.variables = {v.name: v for v in self.model_description.modelVariables}
        self.params = dict(params or {})
        self.messages: list[str] = []
        self._reported = 0  # messages[:_reported] were in an earlier error already
        self._fmu: Any = None  # fmpy's FMU2Slave while instantiated
        try:  # on any failure the instance is freed and the unpacked FMU removed, then the error raised
            self._instantiate(instance_name, template)
            self._bind()
            self.reset()
        except BaseException:
            self.close()
            raise

    def _instantiate(self, instance_name: str, template: Plant | None) -> None:
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = self._logger
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(_LIBC.calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(_LIBC.free)
        # No fmpy logger proxy here: it keeps one process-wide pointer to the last callback it
        # wrapped, which dangles once that Plant is freed. The QuadrotorWind FMU formats its
        # messages itself and passes no variadic arguments, so a plain ctypes callback is enough.
        if template is not None and template._fmu is not None:
            # another instance of the same binary: share the template's loaded functions (fmpy
            # sets up ~50 ctypes prototypes per object, ~3 ms) and take one more reference on the
            # library, which freeInstance() gives back
            fmu = copy.copy(template._fmu)
            fmu.instanceName = instance_name
            ctypes.CDLL(fmu.dll._name)
        else:
            fmu = FMU2Slave(
                guid=self.model_description.guid,
                unzipDirectory=self.unzip_dir,
                modelIdentifier=self.model_description.coSimulation.modelIdentifier,
                instanceName=instance_name,
            )
        self._call(fmu.instantiate, callbacks=self._callbacks)
        self._fmu = fmu  # only once instantiated: close() frees what exists

    def _bind(self) -> None:
        """The hot path: raw ctypes functions and preallocated buffers."""
        fmu = self._fmu
        self._comp = fmu.component
        self._set_real = fmu._functions["fmi2SetReal"]
        self._get_real = fmu._functions["fmi2GetReal"]
        self._do_step = fmu._functions["fmi2DoStep"]
        self._vr_in = self._vr_array(INPUT_NAMES)
        self._vr_out = self._vr_array(OUTPUT_NAMES)
        self._buffers()

    def _buffers(self) -> None:
        """The preallocated input and output arrays the hot path hands to the FMU, and the clock."""
        dbl = ctypes.POINTER(ctypes.c_double)
        self.inputs = np.zeros(len(INPUT_NAMES))
        self.out = np.zeros(len(OUTPUT_NAMES))
        self._in_ptr = self.inputs.ctypes.data_as(dbl)
        self._out_ptr = self.out.ctypes.data_as(dbl)
        self.index = {n: i for i, n in enumerate(OUTPUT_NAMES)}
        self.time = 0.0

    # ------------------------------------------------------------------ lifecycle
    def _log(self, env: Any, instance: Any, status: int, category: bytes, message: bytes) -> None:
        self.messages.append(message.decode("utf-8", "replace"))

    def _call(self, fn: Any, *args: Any, **kwargs: Any) -> Any:
        n = len(self.messages)
        try:
            return fn(*args, **kwargs)
        except Exception as exc:
            log = "; ".join(self.messages[n:]) or "no message from the FMU"
            raise PlantError(f"{getattr(fn, '__name__', fn)} failed: {log}") from exc

    def _check(self, status: int, what: str) -> None:
        if status > 1:  # fmi2Discard, fmi2Error, fmi2Fatal: the FMU's messages since the last error
            new, self._reported = self.messages[self._reported :], len(self.messages)
            log = "; ".join(new[-3:]) or "no message from the FMU"
            raise PlantError(f"{what} returned status {status}: {log}")

    def _vr_array(self, names: Sequence[str]) -> Any:
        try:
            refs = [self.variables[n].valueReference for n in names]
        except KeyError as exc:
            raise KeyError(f"the FMU has no variable {exc.args[0]!r}") from None
        return (ctypes.c_uint * len(refs))(*refs)

    def reset(
        self,
        params: Mapping[str, float] | None = None,
        x0: Sequence[float] | None = None,
        v0: Sequence[float] | None = None,
        R0: np.ndarray | None = None,
        Omega0: Sequence[float] | None = None,
        t0: float = 0.0,
    ) -> np.ndarray:
        """Reset the instance, apply parameters and initial state, initialise; returns ``out``."""
        fmu = self._fmu
        self._call(fmu.reset)
        values = dict(self.params)
        values.update(params or {})
        for name, vec in (("x0", x0), ("v0", v0), ("Omega0", Omega0)):
            if vec is not None:
                values.update({f"{name}_{i + 1}": float(vec[i]) for i in range(3)})
        if R0 is not None:
            R0 = np.asarray(R0, dtype=float).reshape(3, 3)
            values.update({f"R0_{i + 1}{j + 1}": R0[i, j] for i in range(3) for j in range(3)})
        aero = values.pop("aero", None)
        self._set_parameters(values)
        if aero is not None:
            self._call(fmu.setBoolean, [self.variables["aero"].valueReference], [bool(aero)])
        self._initialise(t0)
        self.time = t0
        return self._read()

    def _set_parameters(self, values: Mapping[str, float]) -> None:
        """Real parameters by their (FMI 2.0) names."""
        if values:
            self._call(self._fmu.setReal, list(self._vr_array(list(values))), list(map(float, values.values())))

    def _initialise(self, t0: float) -> None:
        """Initialise with the rotors commanded at this vehicle's hover speed: a rotor starts at its
        command (docs/model.md section 9), so a vehicle with motor lag starts in trim."""
        self._enter_initialisation(t0)
        hover = float(self.get(["omega_hover"])[0])
        self._set_parameters(dict.fromkeys(layout.INPUTS[layout.IN["omega"]], hover))
        self._call(self._fmu.exitInitializationMode)

    def _enter_initialisation(self, t0: float) -> None:
        self._call(self._fmu.setupExperiment, startTime=t0)
        self._call(self._fmu.enterInitializationMode)

    def _read(self) -> np.ndarray:
        """All outputs into ``out`` (the FMU's values now)."""
        self._check(self._get_real(self._comp, self._vr_out, len(self._vr_out), self._out_ptr), "fmi2GetReal")
        return self.out

    def close(self) -> None:
        """Terminate and free the instance and remove the unpacked FMU (idempotent)."""
        if self._fmu is not None:
            try:
                self._fmu.terminate()
            except Exception:
                pass
            self._fmu.freeInstance()
            self._fmu = None
        if self._owns_unzip and self.unzip_dir:
            shutil.rmtree(self.unzip_dir, ignore_errors=True)
            self.unzip_dir = ""

    def __enter__(self) -> Plant:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass

    # ------------------------------------------------------------------ simulation
    def step(
        self, omega: Sequence[float], vw: Sequence[float], h: float, dvw: Sequence[float] | None = None
    ) -> np.ndarray:
        """Hold rotor speeds ``omega`` (4,) rad/s and wind ``vw`` (3,) m/s (and the hubs' offsets
        ``dvw`` (12,) m/s of a wind field, :func:`quadnn.layout.set_inputs`) for ``h`` s.

        Returns ``out`` (len(OUTPUT_NAMES),), overwritten by the next call.
        """
        layout.set_inputs(self.inputs, omega, vw, dvw)
        c = self._comp
        self._check(self._set_real(c, self._vr_in, len(self._vr_in), self._in_ptr), "fmi2SetReal")
        self._check(self._do_step(c, self.time, h, 1), "fmi2DoStep")
        self._check(self._get_real(c, self._vr_out, len(self._vr_out), self._out_ptr), "fmi2GetReal")
        self.time += h
        return self.out

    def evaluate(self, omega: Sequence[float], vw: Sequence[float], dvw: Sequence[float] | None = None) -> np.ndarray:
        """Set the inputs and read the outputs at the current state, without advancing time."""
        layout.set_inputs(self.inputs, omega, vw, dvw)
        self._check(self._set_real(self._comp, self._vr_in, len(self._vr_in), self._in_ptr), "fmi2SetReal")
        self._check(self._get_real(self._comp, self._vr_out, len(self._vr_out), self._out_ptr), "fmi2GetReal")
        return self.out

    def set(self, values: Mapping[str, float]) -> np.ndarray:
        """Set tunable parameters (``m``, ``J_11``, ``eta_3``, ``tau_up``, ...; docs/model.md section 9)
        between steps through ``fmi2SetReal``; they act from the next step. Returns ``out`` re-read
        (the diagnostics at the new values). Raises :class:`PlantError` with the FMU's message for a
        fixed or unknown name or a value out of range, and then changes nothing."""
        self._set_parameters(values)
        return self._read()

    def get(self, names: Sequence[str]) -> np.ndarray:
        """Read any Real variables by name (slow path, for parameters and checks)."""
        refs = self._vr_array(names)
        vals = (ctypes.c_double * len(refs))()
        self._check(self._get_real(self._comp, refs, len(refs), vals), "fmi2GetReal")
        return np.array(vals[:])

    def state(self) -> dict[str, np.ndarray]:
        """The current state as ``x (3,), v (3,), R (3, 3), Omega (3,)``."""
        x, v, R, Omega = layout.state_parts(self.out)
        return {"x": x.copy(), "v": v.copy(), "R": R.copy(), "Omega": Omega.copy()}

    # ------------------------------------------------------------------ checkpoints
    def snapshot(self) -> bytes:
        """Everything the instance holds (the FMU's serialised FMI state: parameters, inputs, states,
        time, mode) as bytes: a checkpoint to :meth:`restore` here later, or into another instance
        of the same FMU binary to fork the flight (:meth:`BatchPlant.fork`)."""
        fmu = self._fmu
        st = self._call(fmu.getFMUState)
        try:
            blob = bytes(self._call(fmu.serializeFMUState, st))
        finally:
            self._call(fmu.freeFMUState, st)
        return struct.pack("<d", self.time) + blob

    def restore(self, snapshot: bytes) -> np.ndarray:
        """Continue from a :meth:`snapshot` (of this or another instance): bit for bit as the
        instance it was taken from would have. Returns ``out``."""
        (t,) = struct.unpack_from("<d", snapshot)
        fmu = self._fmu
        st = self._call(fmu.deserializeFMUState, snapshot[8:])
        try:
            self._call(fmu.setFMUState, st)
        finally:
            self._call(fmu.freeFMUState, st)
        self.time = t
        return self._read()


class Plant3(Plant):
    """The same plant through the FMI 3.0 API (``QuadrotorWind3.fmu``): quadnn's scalar layout
    (:mod:`quadnn.layout`) read and written as the FMU's arrays (``x``, ``v``, ``R``, ``Omega``,
    ``omega``, ``vw``, ...), one ``fmi3GetFloat64``/``fmi3SetFloat64`` call per step each way."""

    def _instantiate(self, instance_name: str, template: Plant | None) -> None:

        md = self.model_description
        fmu = FMU3Slave(guid=md.guid, unzipDirectory=self.unzip_dir, modelIdentifier=md.coSimulation.modelIdentifier,
                        instanceName=instance_name)  # fmt: skip
        self._call(fmu.instantiate, logMessage=self._log3)
        self._fmu = fmu
        # the arrays' members under their FMI 2.0 (quadnn.layout) names: R -> R_11 .. R_33 (generated)
        self._members = {v.name: list(ARRAYS_3.get(v.name, (v.name,))) for v in md.modelVariables}
        self._owner = {m: (name, k) for name, ms in self._members.items() for k, m in enumerate(ms)}

    def _log3(self, env: Any, status: int, category: bytes, message: bytes) -> None:
        self._log(env, None, status, category, message)

    def _arrays(self, names: Sequence[str]) -> tuple[Any, int]:
        """The FMI 3.0 value references whose arrays hold ``names`` in this order, and their count."""
        groups = list(dict.fromkeys(self._owner[n][0] for n in names))
        if [m for g in groups for m in self._members[g]] != list(names):
            raise PlantError(f"the FMI 3.0 arrays do not hold {list(names)[:3]}... in quadnn's order")
        refs = [self.variables[g].valueReference for g in groups]
        return (ctypes.c_uint * len(refs))(*refs), len(names)

    def _bind(self) -> None:
        fmu = self._fmu
        self._comp = fmu.component
        dll = fmu.dll
        dbl = ctypes.POINTER(ctypes.c_double)
        for name in ("fmi3SetFloat64", "fmi3GetFloat64"):
            getattr(dll, name).argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_uint), ctypes.c_size_t, dbl,
                                           ctypes.c_size_t]  # fmt: skip
        self._set3, self._get3 = dll.fmi3SetFloat64, dll.fmi3GetFloat64
        self._vr_in, self._n_in = self._arrays(INPUT_NAMES)
        self._vr_out, self._n_out = self._arrays(OUTPUT_NAMES)
        self._buffers()

    def _read(self) -> np.ndarray:
        self._check(self._get3(self._comp, self._vr_out, len(self._vr_out), self._out_ptr, self._n_out),
                    "fmi3GetFloat64")  # fmt: skip
        return self.out

    def _set_parameters(self, values: Mapping[str, float], current: bool = False) -> None:
        """Scalar names (m, J_11, R0_12) into the FMU's variables, arrays filled from their start values
        (``current``: from their values now, so that setting ``eta_2`` keeps an earlier ``eta_3``)."""
        arrays: dict[str, list[float]] = {}
        for name, val in values.items():
            group, k = self._owner[name]
            if group not in arrays:
                members = self._members[group]
                arrays[group] = [float(x) for x in self.get(members)] if current else self.start_values(group)
            arrays[group][k] = float(val)
        for group, vals in arrays.items():
            self._call(self._fmu.setFloat64, [self.variables[group].valueReference], vals)

    def set(self, values: Mapping[str, float]) -> np.ndarray:
        self._set_parameters(values, current=True)
        return self._read()

    def _enter_initialisation(self, t0: float) -> None:
        self._call(self._fmu.enterInitializationMode, startTime=t0)

    def start_values(self, name: str) -> list[float]:
        """A variable's start values (one per member)."""
        return [float(x) for x in str(self.variables[name].start).split()]

    def step(
        self, omega: Sequence[float], vw: Sequence[float], h: float, dvw: Sequence[float] | None = None
    ) -> np.ndarray:
        layout.set_inputs(self.inputs, omega, vw, dvw)
        self._check(self._set3(self._comp, self._vr_in, len(self._vr_in), self._in_ptr, self._n_in), "fmi3SetFloat64")
        try:
            self._fmu.doStep(self.time, h)
        except Exception as exc:
            raise PlantError(f"fmi3DoStep failed: {'; '.join(self.messages[-3:]) or exc}") from exc
        self.time += h
        return self._read()

    def evaluate(self, omega: Sequence[float], vw: Sequence[float], dvw: Sequence[float] | None = None) -> np.ndarray:
        layout.set_inputs(self.inputs, omega, vw, dvw)
        self._check(self._set3(self._comp, self._vr_in, len(self._vr_in), self._in_ptr, self._n_in), "fmi3SetFloat64")
        return self._read()

    def get(self, names: Sequence[str]) -> np.ndarray:
        refs, n = self._arrays(names)
        vals = (ctypes.c_double * n)()
        self._check(self._get3(self._comp, refs, len(refs), vals, n), "fmi3GetFloat64")
        return np.array(vals[:])


def plant_class(model_description: Any) -> type[Plant]:
    """:class:`Plant` for an FMI 2.0 FMU, :class:`Plant3` for FMI 3.0."""
    return Plant3 if str(model_description.fmiVersion).startswith("3") else Plant


def _batch_step(dll: Any) -> Any:
    """The FMU binary's ``qw_batch_step`` (``None`` without the extension): ``int (void **comps,
    size_t n, double *inputs, double t, double h, unsigned *vr_out, size_t nout, double *outputs,
    size_t stride, int *status)`` (fmu/src/fmi2.c). Without ctypes argtypes, so every argument must be
    passed as its ctypes object (:meth:`BatchPlant._run_chunk` keeps them built): argtypes'
    conversion per call is ~2 of a one-vehicle step's ~7 us."""
    fn = getattr(dll, "qw_batch_step", None)
    if fn is not None:
        fn.restype = ctypes.c_int
    return fn


class BatchCall(NamedTuple):
    """What a foreign loop needs to call the FMU binary's ``qw_batch_step`` on every vehicle itself
    (quadnn.compiled.native_loop), as addresses: the function, the instances, the input and status arrays,
    the value references to read back and their count, and the FMU-state functions."""

    step: int
    comps: int
    inputs: int
    status: int
    vr: int
    n_vr: int
    get_state: int
    set_state: int
    free_state: int


class BatchPlant:
    """``n`` Co-Simulation instances of the FMU, stepped together.

    Each step is one foreign call into the FMU binary's ``qw_batch_step`` (a documented
    extension beside the FMI functions) that sets inputs, steps and reads outputs for every
    active instance; with ``threads > 1`` the instances are split between threads (ctypes
    releases the GIL). Vehicles can be deactivated (e.g. after divergence): they are no longer
    stepped and their last outputs are kept. ``out`` is ``(n, len(OUTPUT_NAMES))``.
    """

    def __init__(
        self,
        n: int,
        fmu_path: str | os.PathLike | None = None,
        params: Mapping[str, float] | None = None,
        threads: int = 1,
    ) -> None:
        self.plants: list[Plant] = []
        self._pool: ThreadPoolExecutor | None = None
        self._unzip = ""
        path = Path(fmu_path) if fmu_path is not None else default_fmu_path()
        md, self._unzip = open_fmu(path)  # parsed and unpacked once for all instances
        cls = plant_class(md)
        try:
            for i in range(n):
                self.plants.append(
                    cls(
                        path,
                        params,
                        instance_name=f"vehicle{i}",
                        unzip_dir=self._unzip,
                        model_description=md,
                        template=self.plants[0] if self.plants else None,
                    )
                )
        except Exception:
            self.close()
            raise
        first = self.plants[0]
        self.index = first.index
        self._vr_out = first._vr_out
        # the extension steps FMI 2.0 instances; an FMI 3.0 FMU is stepped instance by instance
        self._fn: Any = _batch_step(first._fmu.dll) if cls is Plant else None
        self._dll = first._fmu.dll if self._fn is not None else None
        self.n = n
        self.out = np.zeros((n, len(OUTPUT_NAMES)))
        self._n_out = ctypes.c_size_t(self.out.shape[1])
        self.inputs = np.zeros((n, len(INPUT_NAMES)))
        self.threads = max(1, int(threads))
        self.time = 0.0
        # OUTPUT_NAMES starts with the states (the batch extension can read only those)
        self._vr_state = first._vr_array(STATE_NAMES) if cls is Plant else first._vr_out
        self.diagnostics = True
        self.set_active(np.ones(n, dtype=bool))
        self._gather_outputs()

    @property
    def isa(self) -> str:
        """The instruction set the FMU's lane kernel runs with on this CPU (``avx512f``, ``avx2`` or
        ``baseline``, picked when the library loads); ``none`` for an FMU without the extension."""
        if self._dll is None:
            return "none"
        self._dll.qw_batch_isa.restype = ctypes.c_char_p
        return self._dll.qw_batch_isa().decode()

    @property
    def lanes(self) -> bool:
        """Whether the extension steps vehicles with the same parameters ``QW_LANES`` (8) at a time
        (fmu/src/lanes.c, the default) rather than one ``fmi2DoStep`` each. Both give the same states
        to the bit (tests/test_plant_lanes.py); the setting belongs to the loaded FMU binary, so it
        holds for every BatchPlant of that binary in the process."""
        return self._dll is not None and bool(self._dll.qw_batch_config(-1))

    @lanes.setter
    def lanes(self, on: bool) -> None:
        if self._dll is not None:
            self._dll.qw_batch_config(int(bool(on)))

    @property
    def diagnostics(self) -> bool:
        """Whether :meth:`step` refreshes the diagnostic outputs (``T``, ``Delta1``, ...) besides the
        states. Off, the FMU skips one model evaluation per step (~20 % of its time) and those
        columns of ``out`` keep their last values."""
        return self._diagnostics

    @diagnostics.setter
    def diagnostics(self, on: bool) -> None:
        self._diagnostics = bool(on)
        self._vr_step = self._vr_out if on else self._vr_state
        self._n_vr = ctypes.c_size_t(len(self._vr_step))

    @property
    def all_active(self) -> bool:
        """Whether every vehicle is stepped (none deactivated)."""
        return self._all

    @property
    def has_batch_step(self) -> bool:
        """Whether the FMU binary has the batch extension ``qw_batch_step`` (an FMI 2.0 package FMU)."""
        return self._fn is not None

    def batch_call(self) -> BatchCall | None:
        """The batch step as a foreign loop calls it (:class:`BatchCall`), for the active vehicles in
        one call; None without the extension or when threads split them into several calls."""
        if self._fn is None or len(self._chunks) != 1:
            return None
        comps, _, inputs, _, status = self._chunks[0]

        def address(x: Any) -> int:
            return int(ctypes.cast(x, ctypes.c_void_p).value or 0)

        get, set_, free = (address(getattr(self._dll, f"fmi2{n}FMUstate")) for n in ("Get", "Set", "Free"))
        return BatchCall(step=address(self._fn), comps=address(comps), inputs=address(inputs), status=address(status),
                         vr=ctypes.addressof(self._vr_step), n_vr=self._n_vr.value, get_state=get, set_state=set_,
                         free_state=free)  # fmt: skip

    def _gather_outputs(self) -> None:
        for i, p in enumerate(self.plants):
            self.out[i] = p.out

    def set_active(self, mask: np.ndarray) -> None:
        """Step only the vehicles where ``mask`` is true."""
        self.active = np.flatnonzero(mask)
        self._all = len(self.active) == self.n
        k = len(self.active)
        n_in = len(INPUT_NAMES)
        self._in_c = self.inputs if self._all else np.zeros((k, n_in))
        self._out_c = self.out if self._all else self.out[self.active].copy()
        self._status = np.zeros(k, dtype=np.int32)
        comps = [self.plants[i]._comp for i in self.active]
        self._comps = (ctypes.c_void_p * max(k, 1))(*comps)
        nt = min(self.threads, max(k, 1))
        bounds = [int(b) for b in np.linspace(0, k, nt + 1).astype(int)]
        dp, ip = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int)
        vsize, dsize = ctypes.sizeof(ctypes.c_void_p), ctypes.sizeof(ctypes.c_double)
        base = ctypes.addressof(self._comps)
        self._chunks = [
            (
                ctypes.cast(ctypes.c_void_p(base + a * vsize), ctypes.POINTER(ctypes.c_void_p)),
                ctypes.c_size_t(b - a),
                ctypes.cast(ctypes.c_void_p(self._in_c.ctypes.data + a * n_in * dsize), dp),
                ctypes.cast(ctypes.c_void_p(self._out_c.ctypes.data + a * self.out.shape[1] * dsize), dp),
                ctypes.cast(ctypes.c_void_p(self._status.ctypes.data + a * 4), ip),
            )
            for a, b in zip(bounds[:-1], bounds[1:], strict=True)
            if b > a
        ]
        if len(self._chunks) > 1 and self._pool is None:
            self._pool = ThreadPoolExecutor(self.threads)

    def reset(
        self,
        x0: np.ndarray | None = None,
        v0: np.ndarray | None = None,
        R0: np.ndarray | None = None,
        Omega0: np.ndarray | None = None,
        params: Mapping[str, float] | None = None,
    ) -> np.ndarray:
        """Reset every instance; initial conditions may be ``(3,)`` or per vehicle ``(n, 3)``."""

        def pick(a: Any, i: int, shape: tuple[int, ...]) -> Any:
            if a is None:
                return None
            a = np.asarray(a, float)
            return a if a.shape == shape else a[i]

        for i, p in enumerate(self.plants):
            p.reset(params, pick(x0, i, (3,)), pick(v0, i, (3,)), pick(R0, i, (3, 3)), pick(Omega0, i, (3,)))
        self.time = 0.0
        self.set_active(np.ones(self.n, dtype=bool))
        self._gather_outputs()
        return self.out

    def set(self, values: Mapping[str, float], vehicles: Sequence[int] | None = None) -> np.ndarray:
        """:meth:`Plant.set` on ``vehicles`` (default: all), e.g. a timed event; returns ``out``."""
        for i in range(self.n) if vehicles is None else vehicles:
            self.out[i] = self.plants[i].set(values)  # the instance's outputs now (the batch's are newer)
        return self.out

    def fork(self, snapshot: bytes) -> np.ndarray:
        """Every instance continues from one :meth:`Plant.snapshot` (e.g. a vehicle trimmed once in
        steady wind, then flown by many Monte-Carlo seeds). Returns ``out``."""
        for p in self.plants:
            p.restore(snapshot)
        self.time = self.plants[0].time
        self.set_active(np.ones(self.n, dtype=bool))
        self._gather_outputs()
        return self.out

    def _run_chunk(self, chunk: tuple, h: float) -> int:
        comps, k, inp, out, status = chunk  # (k: a c_size_t)
        t, dt = ctypes.c_double(self.time), ctypes.c_double(h)
        return self._fn(comps, k, inp, t, dt, self._vr_step, self._n_vr, out, self._n_out, status)

    def step(self, omega: np.ndarray, vw: np.ndarray, h: float, dvw: np.ndarray | None = None) -> np.ndarray:
        """Hold ``omega (n, 4)`` and ``vw (n, 3)`` (and a wind field's hub offsets ``dvw (n, 12)``)
        for ``h`` s on the active vehicles; returns ``out``.

        Raises :class:`PlantError` naming the failing vehicles; their outputs are left as they were.
        """
        if self._all:
            layout.set_inputs(self.inputs, omega, vw, dvw)
        else:
            sub = None if dvw is None else dvw[self.active]
            layout.set_inputs(self._in_c, omega[self.active], vw[self.active], sub)
        if self._fn is None:  # an FMU without the extension: one FMI call per instance
            worst, self._status[:] = 0, 0
            for j, i in enumerate(self.active):
                u = self._in_c[j]
                try:
                    omega_j, vw_j, dvw_j = (u[layout.IN[name]] for name in ("omega", "vw", "dvw"))
                    self._out_c[j] = self.plants[i].step(omega_j, vw_j, h, dvw_j)
                except PlantError:
                    worst, self._status[j] = 3, 3
        elif len(self._chunks) == 1:
            worst = self._run_chunk(self._chunks[0], h)
        else:
            assert self._pool is not None
            worst = max(self._pool.map(self._run_chunk, self._chunks, [h] * len(self._chunks)))
        if not self._all:
            self.out[self.active] = self._out_c
        self.time += h
        if worst > 1:
            raise self.failure()
        return self.out

    def failure(self) -> PlantError:
        """The error of the last step, naming the vehicles whose status says they failed."""
        bad = [int(self.active[j]) for j in np.flatnonzero(self._status > 1)]
        msgs = "; ".join(m for i in bad[:3] for m in self.plants[i].messages[-1:])
        return PlantError(f"vehicles {bad} failed at t={self.time:g}: {msgs}", bad)

    def close(self) -> None:
        for p in self.plants:
            p.close()
        self.plants = []
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None
        if getattr(self, "_unzip", None):
            shutil.rmtree(self._unzip, ignore_errors=True)
            self._unzip = ""

    def __enter__(self) -> BatchPlant:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


__all__ = [
    "Plant",
    "BatchPlant",
    "BatchCall",
    "PlantError",
    "default_fmu_path",
    "OUTPUT_NAMES",
    "INPUT_NAMES",
    "STATE_NAMES",
    "DIAGNOSTIC_NAMES",
]
