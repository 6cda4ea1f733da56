"""The closed loop in C for the compiled backend: :class:`NativeLoop` flies windows of periods of
a :class:`~quadnn.simulation.Flight` without Python in the period.

A one-vehicle period costs ~15 us of compiled controller and plant and, in Python, ~50 numpy and
torch calls around them (reference, wind, monitor, log, metrics): ~100 us. On the compiled
backend the loop runs instead in ``csrc/loop1.c``, which calls the control period's AOTInductor
artifact through its C interface (per chunk of vehicles, in the artifact's layout) and the FMU
binary's ``qw_batch_step``, and does the monitor's fast test, the log rows and the metrics row in
C, with the same floating-point operations as :meth:`Flight.step <quadnn.simulation.Flight.step>`
(results equal to the bit, ``tests/test_native_loop.py``). What is not the common case goes back
to Python: a period the monitor's fast test does not pass is handed back unflown (the controller
state is committed only after it passes) and :meth:`Flight.step` flies it with the detailed
checks; a plant failure is reported as :meth:`Flight.step` reports it; once a vehicle has stopped
the flight goes on in Python. A window of several chunks is flown chunk by chunk (see
:attr:`NativeLoop.chunk_by_chunk`).

The reference and the wind of a window are computed before it, in one vectorised call where the
model offers one (:func:`quadnn.trajectory.reference_window`, :class:`WindAhead`). A wind field over
the airframe depends on where the vehicles are: the C loop calls back into Python once per period
and chunk for it (:meth:`NativeLoop._field_rows`, ~10 us a call beside the field's own cost).

The C source is compiled on first use with the system's gcc into the per-user cache
(``<cache>/native``), recorded and checked like every other artifact there.
"""

from __future__ import annotations

import ctypes
import os
import sys
import zipfile
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import torch

from quadnn import cache, layout
from quadnn.compiled.loop1 import NativeLoopUnavailableError, library
from quadnn.locking import locked
from quadnn.trajectory import reference_window
from quadnn.wind import WindSampler, wind_window
from quadnn.wind.field import N_POINTS

if TYPE_CHECKING:
    from quadnn.simulation import Flight

MAX_DIM = 8  # QN_MAX_DIM in loop1.c
#: periods per window at most: the reference and wind of a window are computed at once
WINDOW = 256


def model_library(pt2: Path) -> Path:
    """The shared library inside the AOTInductor package ``pt2`` (itself checked by :mod:`quadnn.compiled.aot`),
    extracted beside it once and recorded."""
    so = pt2.with_suffix(".so")
    with locked(pt2.parent / f".{so.stem}.so.lock"):
        if not cache.verified(so):
            with cache.trusted(pt2) as verified_pt2, zipfile.ZipFile(verified_pt2) as z:
                names = [n for n in z.namelist() if n.endswith(".so") and "/data/aotinductor/model/" in n]
                extra = [n for n in z.namelist() if "/data/aotinductor/model/" in n and n.rsplit(".", 1)[-1]
                         not in ("so", "cpp", "json")]  # fmt: skip
                if len(names) != 1 or extra:
                    raise NativeLoopUnavailableError(f"{pt2.name}: not one self-contained library ({names + extra})")
                tmp = so.with_name(f".{so.stem}.{os.getpid()}.tmp.so")
                fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_NOFOLLOW, 0o700)
                with os.fdopen(fd, "wb") as f:
                    f.write(z.read(names[0]))
            os.replace(tmp, so)
            cache.record(so)
    return so


def _torch_library() -> str:
    return str(Path(torch.__file__).resolve().parent / "lib" / "libtorch_cpu.so")


class _Window(ctypes.Structure):
    """``qn_window`` of loop1.c, field for field."""

    P = ctypes.c_void_p
    I = ctypes.c_int64  # noqa: E741
    D = ctypes.c_double
    _fields_ = [
        ("k0", I), ("n", I), ("dt", D), ("B", I), ("batch_last", I), ("start", P), ("size", P), ("wind", P),
        ("xd", P), ("b1d", P), ("n_col", I), ("out", P), ("n_outputs", I), ("n_states", I),
        ("step", P), ("comps", P), ("inputs", P), ("n_inputs", I), ("omega_in", I),
        ("vw_in", I), ("vr", P), ("n_vr", I), ("status", P), ("time", D), ("lim_at", P), ("lim", P), ("n_lim", I),
        ("log", P), ("log_every", I), ("n_log_cols", I), ("plan", P), ("n_plan", I), ("h", P), ("h_cols", P),
        ("n_h", I), ("j", I), ("done", I), ("why", I), ("t_ctrl", D), ("t_log", D), ("t_plant", D),
        ("get_state", P), ("set_state", P), ("free_state", P), ("rates", I), ("n_rates", I), ("noise", P),
        ("n_noise", I), ("field", P), ("hubs", P), ("field_pts", P), ("field_w", P), ("vw_total", P),
        ("dvw_in", I), ("split", D),
    ]  # fmt: skip


#: ``field_fn`` of loop1.c: ``(k, s0, n) -> 0`` (done) or nonzero (failed)
FIELD_FN = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_int64, ctypes.c_int64, ctypes.c_int64)


class WindAhead:
    """A wind sampler read ahead: :meth:`window` draws the samples of the next periods at once and
    keeps those not yet used, so that the samples reach the loop in period order however the
    periods are split between the native and the Python loop (a sampler is a stream: Dryden's
    noise advances per call)."""

    def __init__(self, sampler: WindSampler) -> None:
        self.sampler = sampler
        self._k = 0  # the first period drawn ahead, and the samples from it on
        self._ahead: np.ndarray | None = None

    def __call__(self, k: int, t: float) -> np.ndarray:
        """The wind of period ``k`` at ``t = k dt``: drawn ahead, or drawn now."""
        if self._ahead is None:
            return self.sampler(t)
        assert k == self._k, f"wind drawn ahead from period {self._k}, asked for {k}"
        vw = self._ahead[0]
        self.used(1)
        return vw

    def window(self, k0: int, dt: float, n: int) -> np.ndarray:
        """Periods ``k0 .. k0 + n - 1``: ``(n, B, 3)`` contiguous; kept until :meth:`used`."""
        have = self._ahead if self._ahead is not None else np.empty((0, 0, 3))
        assert self._ahead is None or self._k == k0, "windows follow one another"
        if len(have) < n:
            fresh = wind_window(self.sampler, (k0 + np.arange(len(have), n)) * dt)
            have = fresh if len(have) == 0 else np.concatenate([have, fresh])
        self._k, self._ahead = k0, np.ascontiguousarray(have)
        return self._ahead[:n]

    def used(self, n: int) -> None:
        """The first ``n`` periods drawn ahead were flown."""
        if n and self._ahead is not None:
            self._k += n
            self._ahead = self._ahead[n:] if n < len(self._ahead) else None


def _open_model(
    lib: ctypes.CDLL, so: Path, args: list[list[torch.Tensor]], outputs: list[list[np.ndarray | torch.Tensor]]
) -> int:
    """The artifact ``so`` opened in C with the inputs of chunk ``c`` bound to ``args[c]``'s memory
    (sizes and strides as they are) and its output ``o`` copied to ``outputs[c][o]`` (a dense
    tensor or array of as many doubles); one checked dry run. Returns the ``qn_model`` handle."""
    flat_in = [t for chunk in args for t in chunk]
    flat_out = [o for chunk in outputs for o in chunk]
    n = len(flat_in)
    sizes, strides = np.zeros((n, MAX_DIM), np.int64), np.zeros((n, MAX_DIM), np.int64)
    for i, t in enumerate(flat_in):
        sizes[i, : t.dim()], strides[i, : t.dim()] = t.shape, t.stride()
    ptrs = (ctypes.c_void_p * n)(*(t.data_ptr() for t in flat_in))
    dst = (ctypes.c_void_p * len(flat_out))(*(_address(o) for o in flat_out))
    numel = np.array([o.size if isinstance(o, np.ndarray) else o.numel() for o in flat_out], np.int64)
    ndim = np.array([t.dim() for t in flat_in], np.int64)
    err = ctypes.create_string_buffer(600)
    m = lib.qn_model_open(
        str(so).encode(), _torch_library().encode(), len(args), len(args[0]), ptrs, ndim.ctypes.data,
        sizes.ctypes.data, strides.ctypes.data, len(outputs[0]), dst, numel.ctypes.data, err, len(err),
    )  # fmt: skip
    if not m:
        raise NativeLoopUnavailableError(err.value.decode())
    if lib.qn_model_check(m):  # every output as announced, once
        msg = lib.qn_model_error(m).decode()
        lib.qn_model_close(m)
        raise NativeLoopUnavailableError(msg)
    return int(m)


def _address(buf: np.ndarray | torch.Tensor) -> int:
    return int(buf.ctypes.data) if isinstance(buf, np.ndarray) else int(buf.data_ptr())


def _why_not(flight: Flight) -> str:
    """Why the native loop does not apply to ``flight`` (empty: it does)."""
    f, plant, cs = flight, flight.plant, flight.control
    return (
        "not the compiled backend" if cs.backend != "compiled"
        else "an FMU without the batch extension" if not plant.has_batch_step
        else "plant threads" if plant.batch_call() is None
        else "a reference per vehicle" if f.B > 1 and f.run.trajectory(0.0)[0].dim() > 2
        else "no artifact file" if cs.fn.path is None
        else ""
    )  # fmt: skip


class NativeLoop:
    """The native loop of ``flight`` (compiled backend, the FMU's batch extension, one plant thread;
    a batch shares one reference).

    The vehicles run as the control step's chunks (:attr:`quadnn.period.ControlStep.slices`),
    one artifact call each, in the artifact's layout (batch-last or batch-first): this loop
    stages each chunk's plant states, reference, rotor speeds and block in its own buffers.
    :meth:`fly` flies a window; the constructor binds the buffers and raises
    :class:`NativeLoopUnavailableError` where the loop does not apply.
    """

    #: fly a window chunk by chunk when there are several (False: period by period, all chunks)
    chunk_by_chunk = True

    def __init__(self, flight: Flight) -> None:
        why = _why_not(flight)
        if why:
            raise NativeLoopUnavailableError(why)
        f, cs, rec = flight, flight.control, flight.recorder
        self.flight, self.lib = f, library()
        last, n_col, zeros = cs.fn.batch_last, len(cs.columns), torch.zeros
        self._slices = list(cs.slices)
        shape = (lambda r, n: (*r, n)) if last else (lambda r, n: (n, *r))
        split = f.sensing.split if f.sensing is not None else 0.0  # s; > 0: the period's two commands
        args: list[list[torch.Tensor]] = []
        outputs: list[list[np.ndarray | torch.Tensor]] = []
        self._state: list[list[torch.Tensor]] = []
        self._blocks: list[np.ndarray] = []
        for c, s in enumerate(self._slices):
            n = s.stop - s.start
            staged = [zeros(shape(r, n), dtype=torch.float64) for r in ((cs.n_y,), (5, 3), (3, 3))]
            # the controller state in tensors of this loop's own, bound once (see _sync)
            state = [t.clone(memory_format=torch.contiguous_format) for t in cs.chunk_states[c]]
            cs.chunk_states[c] = list(state)
            args.append([*staged, *cs.param_leaves, *state])
            self._blocks.append(np.zeros(shape((n_col,), n)))
            outputs.append([np.zeros(shape((8 if split > 0 else 4,), n)), self._blocks[-1], *state])
            self._state.append(state)
        if any(t.dtype != torch.float64 or t.dim() > MAX_DIM for t in args[0]):
            raise NativeLoopUnavailableError("an input that is not float64")
        self._keep = (args, outputs)  # the buffers the C side points into live as long as this object
        with cache.trusted(model_library(cs.fn.path), keep=True) as so:  # type: ignore[arg-type]
            self._m = _open_model(self.lib, Path(so), args, outputs)
        self._starts = np.array([s.start for s in self._slices], np.int64)
        self._sizes = np.array([s.stop - s.start for s in self._slices], np.int64)
        w = self._w = _Window()
        w.dt, w.B, w.batch_last = f.dt, f.B, int(last)
        w.start, w.size, w.n_col = self._starts.ctypes.data, self._sizes.ctypes.data, n_col
        w.n_states = layout.N_STATES
        w.n_inputs, w.omega_in, w.vw_in = len(layout.INPUTS), layout.IN["omega"].start, layout.IN["vw"].start
        w.split = split
        self._limits = lim_at, lim = f.monitor.plan  # the envelope, as the monitor describes it (kept alive)
        w.lim_at, w.lim, w.n_lim = lim_at.ctypes.data, lim.ctypes.data, len(lim)
        if f.sensing is not None:  # the rates and the sensor noise after the states (quadnn.period.SENSED)
            w.rates, w.n_rates, w.n_noise = layout.OUT["a"].start, 6, f.sensing.suite.n_noise
            assert layout.OUT["dOmega"].start == w.rates + 3
        # the log row and the metrics row by the recorder's plans (one description, in quadnn.recorder)
        w.log_every, w.n_log_cols = max(rec.log_every, 1), len(rec.columns)
        w.plan, w.n_plan = rec.plan.ctypes.data, len(rec.plan)
        w.h_cols, w.n_h = rec.metrics.cols.ctypes.data, rec.metrics.h.shape[1]
        # periods per window: the window's wind, (n, B, 3), within ~6 MB
        # (and the sensor noise, n_noise columns a period, as much again at most)
        per_period = f.B * max(1, -(-f.sensing.suite.n_noise // 3)) if f.sensing is not None else f.B
        self.window = int(min(WINDOW, max(1, (1 << 18) // per_period)))
        # more than one chunk: each flies the whole window before the next (its state stays in the
        # cache), the FMU's own state functions taking the window back to its start when a period
        # in it is not the common case (then it is flown period by period)
        if self.chunk_by_chunk:
            call = f.plant.batch_call()
            assert call is not None  # (checked by _why_not)
            w.get_state, w.set_state, w.free_state = call.get_state, call.set_state, call.free_state
        if f.field is not None:
            self._bind_field(w)

    def _bind_field(self, w: _Window) -> None:
        """A wind field: evaluated per chunk and period by a callback into numpy/torch (:meth:`_field_rows`)."""
        f = self.flight
        self._hubs = np.ascontiguousarray(f.hubs, dtype=float)
        self._pts, self._fw = np.zeros((f.B, N_POINTS, 3)), np.zeros((f.B, N_POINTS, 3))
        self._vw_total = np.zeros((f.B, 3))
        self._field_fn = FIELD_FN(self._field_rows)  # kept: the C side holds its address
        self._field_error: BaseException | None = None
        w.field = ctypes.cast(self._field_fn, ctypes.c_void_p).value
        w.hubs, w.field_pts, w.field_w = self._hubs.ctypes.data, self._pts.ctypes.data, self._fw.ctypes.data
        w.vw_total, w.dvw_in = self._vw_total.ctypes.data, layout.IN["dvw"].start

    def _field_rows(self, k: int, s0: int, n: int) -> int:
        """loop1.c's field callback: the field at the airframe points loop1.c wrote for vehicles
        ``s0 .. s0 + n - 1`` at period ``k`` (:func:`quadnn.wind.field.airframe_points`, the same
        operations), into the buffer it reads. An exception is kept and raised by :meth:`fly`."""
        try:
            f, rows = self.flight, slice(s0, s0 + n)
            assert f.field is not None
            w = np.asarray(f.field(k * f.dt, self._pts[rows], rows), dtype=float)
            if w.shape != (n, N_POINTS, 3):
                raise ValueError(f"the wind field gives shape {w.shape} for {n} vehicles (need ({n}, 5, 3))")
            self._fw[rows] = w
            return 0
        except BaseException as exc:  # noqa: BLE001 (raised again in fly: never across the C frames)
            self._field_error = exc
            return 1

    @property
    def block(self) -> np.ndarray:
        """The last period's block, ``(B, len(columns))`` (what Flight freezes on a plant failure)."""
        if self._w.batch_last:
            return np.concatenate(self._blocks, axis=1).T
        return np.concatenate(self._blocks, axis=0)

    def close(self) -> None:
        """Free the C side's model container and handles (idempotent)."""
        if getattr(self, "_m", 0):
            self.lib.qn_model_close(self._m)
            self._m = 0

    def __del__(self) -> None:
        self.close()

    def _sync(self) -> None:
        """The controller state back into this loop's tensors where a Python step replaced them."""
        for mine_c, chunk in zip(self._state, self.flight.control.chunk_states, strict=True):
            for i, (mine, cur) in enumerate(zip(mine_c, chunk, strict=True)):
                if cur is not mine:
                    mine.copy_(cur)
                    chunk[i] = mine

    def applies(self) -> bool:
        """Whether the next period may be flown natively: every vehicle flying, no plant change pending."""
        f = self.flight
        return bool(f.monitor.alive.all()) and not f.active_stale and f.plant.all_active

    def fly(self, k0: int, n: int) -> tuple[int, int]:
        """Periods ``k0 ..`` (at most ``n``, within one window and one metrics chunk); returns
        ``(done, why)``: ``why`` 0 all flown, 1 period ``k0 + done`` left to the Python step, 2 the
        plant failed in period ``k0 + done`` (all of it but the plant flown)."""
        f, plant, rec = self.flight, self.flight.plant, self.flight.recorder
        met = rec.metrics
        n = min(n, self.window, len(met.h) - met.j)
        self._sync()
        ts = (k0 + np.arange(n)) * f.dt
        xd, b1d = reference_window(f.run.trajectory, ts)
        xd = np.ascontiguousarray(xd.reshape(n, 15))
        b1d = np.ascontiguousarray(np.broadcast_to(b1d, (n, *b1d.shape[-2:])).reshape(n, 9))
        vw = f.wind.window(k0, f.dt, n)
        w = self._w
        if f.sensing is not None:
            noise = f.sensing.suite.window(k0, n)
            w.noise = noise.ctypes.data if noise.size else 0
        w.k0, w.n, w.wind, w.xd, w.b1d = k0, n, vw.ctypes.data, xd.ctypes.data, b1d.ctypes.data
        w.out, w.n_outputs = plant.out.ctypes.data, plant.out.shape[1]
        call = plant.batch_call()
        assert call is not None  # (checked by _why_not; every vehicle active: applies())
        w.step, w.comps, w.inputs, w.status, w.vr, w.n_vr = call[:6]
        w.time = plant.time
        w.log = 0 if rec.log is None else rec.log.ctypes.data
        w.h, w.j = met.h.ctypes.data, met.j
        w.t_ctrl = w.t_log = w.t_plant = 0.0
        code = self.lib.qn_fly(self._m, ctypes.byref(w))
        if f.field is not None and self._field_error is not None:
            raise self._field_error
        if code < 0:
            raise RuntimeError(f"native loop: {self.lib.qn_model_error(self._m).decode()}")
        done, why = int(w.done), int(w.why)
        plant.time, met.j = w.time, int(w.j)
        flown = done + (why == 2)  # periods logged and counted
        f.wind.used(flown)
        if f.sensing is not None:
            f.sensing.suite.used(flown)
        if flown:
            rec.last_k = k0 + flown - 1
        if met.j == len(met.h):
            met.flush()
        tm = f.timing
        tm.controller, tm.logging, tm.plant = tm.controller + w.t_ctrl, tm.logging + w.t_log, tm.plant + w.t_plant
        tm.steps += flown
        tm.native_steps += flown
        return done, why


def native_loop(flight: Flight) -> NativeLoop | None:
    """The flight's native loop, or ``None`` (with the reason on stderr where it was expected to apply)."""
    try:
        return NativeLoop(flight)
    except NativeLoopUnavailableError as exc:
        if flight.control.backend == "compiled":
            print(f"quadnn: this flight's loop runs in Python ({exc})", file=sys.stderr)
        return None
