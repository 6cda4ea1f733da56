"""``csrc/loop1.c``, the native loop's C, compiled on first use and loaded with its signatures.

Besides the loop (:mod:`quadnn.compiled.native_loop` drives it), the library holds the wind
field's airframe geometry, :func:`airframe_points` and :func:`hub_offsets`, which the Python loop
calls too (:mod:`quadnn.wind.field`): written once, in C, for both loops.
"""

from __future__ import annotations

import ctypes

import numpy as np

from quadnn.compiled import clib

CFLAGS = ["-O2", "-fPIC", "-shared", "-std=c99", "-ffp-contract=off", "-D_POSIX_C_SOURCE=200809L"]

_LIB: ctypes.CDLL | None = None


class NativeLoopUnavailableError(RuntimeError):
    """The native loop cannot run here (the message says why); the Python loop flies instead."""


def library() -> ctypes.CDLL:
    """``loop1.c`` compiled (once per source and machine) into the cache, and loaded."""
    global _LIB
    if _LIB is not None:
        return _LIB
    try:
        lib = clib.load("loop1", CFLAGS, ("-ldl", "-lm"))
    except clib.CompileError as exc:
        raise NativeLoopUnavailableError(str(exc)) from exc
    lib.qn_model_open.restype = ctypes.c_void_p
    lib.qn_model_open.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_int64, ctypes.c_int64, ctypes.c_void_p,
                                  ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int64,
                                  ctypes.c_void_p, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int64]  # fmt: skip
    lib.qn_model_close.argtypes = [ctypes.c_void_p]
    lib.qn_model_check.argtypes = [ctypes.c_void_p]
    lib.qn_model_error.argtypes = [ctypes.c_void_p]
    lib.qn_model_error.restype = ctypes.c_char_p
    lib.qn_fly.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
    lib.qn_fly.restype = ctypes.c_int64
    I, P = ctypes.c_int64, ctypes.c_void_p
    lib.qn_airframe_points.argtypes = [P, I, I, P, P]
    lib.qn_airframe_points.restype = None
    lib.qn_hub_offsets.argtypes = [P, I, P]
    lib.qn_hub_offsets.restype = None
    _LIB = lib
    return lib


def airframe_points(out: np.ndarray, hubs: np.ndarray) -> np.ndarray:
    """Each vehicle's centre and rotor hubs, inertial, ``(B, 5, 3)`` m (``x`` and ``x + R r_j``),
    from plant outputs ``out (B, >= 22)`` and the hubs' body positions ``hubs (4, 3)`` m."""
    out = np.ascontiguousarray(out, dtype=np.float64)
    r = np.ascontiguousarray(hubs, dtype=np.float64)
    if out.ndim != 2 or r.shape != (4, 3):
        raise ValueError(f"airframe_points: out (B, n_outputs) and hubs (4, 3), got {out.shape} and {r.shape}")
    pts = np.empty((len(out), 5, 3))
    library().qn_airframe_points(out.ctypes.data, out.shape[1], len(out), r.ctypes.data, pts.ctypes.data)
    return pts


def hub_offsets(w: np.ndarray) -> np.ndarray:
    """The plant's hub-wind inputs ``dvw (B, 12)`` (rotor-major, ``dvw_ji = w_j - w_centre``) from
    the field at the airframe points ``w (B, 5, 3)`` m/s."""
    w = np.ascontiguousarray(w, dtype=np.float64)
    if w.ndim != 3 or w.shape[1:] != (5, 3):
        raise ValueError(f"hub_offsets: w (B, 5, 3), got {w.shape}")
    dvw = np.empty((len(w), 12))
    library().qn_hub_offsets(w.ctypes.data, len(w), dvw.ctypes.data)
    return dvw
