"""Frozen turbulence: a random, homogeneous, isotropic velocity field carried by the air.

Taylor's hypothesis: the turbulence is frozen in the air mass, which moves with ``advection`` m/s
(set it to the mean wind), so a vehicle meets ``u(x - advection t)``: the spectrum along its path
through the air is the field's spatial spectrum, and the rotors, at different points, meet
different air: the rotational components (MIL-F-8785C's ``p_g, q_g, r_g``) are the field's own
gradient across the airframe, not a separate model.

The field is a sum of ``modes`` random Fourier modes (Kraichnan 1970; the randomised spectral
method of Majda & Kramer 1999, section 2):

    u(y) = sum_m a_m cos(k_m . y + phi_m),   |a_m|^2 = 6 sigma^2 / modes,  a_m . k_m = 0,

with the wave vectors' magnitudes drawn from the energy spectrum ``E(k)``, their directions uniform
on the sphere, ``a_m`` uniform in the plane normal to ``k_m`` (divergence-free) and ``phi_m``
uniform: the ensemble has exactly the isotropic spectrum tensor of ``E`` and variance ``sigma^2``
per component, for any number of modes (more modes: each realisation closer to Gaussian).

Spectra, with ``kappa = k l``: ``E ~ kappa^4 / (1 + kappa^2)^p``:

- ``dryden``: ``p = 3``, ``l = L``: the longitudinal correlation along a line is ``exp(-r / L)``,
  Dryden's (MIL-F-8785C 3.7.2.2), and the transverse spectra are Dryden's second-order forms;
- ``von_karman``: ``p = 17/6``, ``l = 1.339 L`` (the von Karman spectrum, MIL-F-8785C 3.7.2.1),
  so that ``L`` is the longitudinal integral scale.

Sampling ``|k|``: with ``y = kappa^2``, ``y / (1 + y)`` is Beta(5/2, p - 5/2) distributed (the
spectrum above in that variable), so ``kappa = sqrt(X / (1 - X))``, ``X ~ Beta``, drawn by the
inverse of its CDF. The spectrum is cut at the wavelength ``min_wavelength`` (default 0.3 m, about a
rotor's diameter: the FMU takes the air at a hub as the whole disc's, and eddies smaller than a
disc would average out over it rather than reach its thrust). The variance stays ``sigma^2`` (the
cut spectrum is renormalised); the cut holds ``1 - I(x_max; 5/2, p - 5/2)`` of the energy (at
``L = 10`` m: 3.4 % for von Karman, 0.8 % for Dryden; 1.2 % and 0.2 % at 50 m). Isotropy is a
choice: MIL-F-8785C's low-altitude forms give different ``sigma`` and ``L`` per axis, which no
single divergence-free field has; ``wind.turbulence`` (``quadnn.wind.dryden``) keeps those, in time.
"""

from __future__ import annotations

import ctypes
import functools
import math
from collections.abc import Sequence

import numpy as np
from scipy.special import betainc, betaincinv

from quadnn.compiled import clib
from quadnn.wind.base import FieldSampler, register
from quadnn.wind.field import SpatialField, number, vector

#: ``p`` of the energy spectrum and ``l / L`` per spectrum (module docstring)
SPECTRA = {"dryden": (3.0, 1.0), "von_karman": (17.0 / 6.0, 1.339)}


@register("frozen_turbulence")
class FrozenTurbulence(SpatialField):
    """Isotropic turbulence of ``sigma`` m/s per component and longitudinal integral scale
    ``length`` m, spectrum ``dryden`` or ``von_karman``, ``modes`` Fourier modes per vehicle,
    frozen in air moving at ``advection`` m/s (inertial), no eddies below ``min_wavelength`` m."""

    def __init__(
        self,
        sigma: float = 1.0,
        length: float = 10.0,
        spectrum: str = "von_karman",
        modes: int = 32,
        advection: Sequence[float] = (0.0, 0.0, 0.0),
        min_wavelength: float = 0.3,
    ) -> None:
        if spectrum not in SPECTRA:
            raise ValueError(f"frozen_turbulence spectrum = {spectrum!r}: allowed {sorted(SPECTRA)}")
        if isinstance(modes, bool) or not isinstance(modes, int) or not 1 <= modes <= 4096:
            raise ValueError(f"frozen_turbulence modes = {modes!r}: must be an integer in [1, 4096]")
        a = vector("frozen_turbulence advection", advection)  # m/s
        self.sigma = number("frozen_turbulence sigma", sigma, 0.0)
        self.length = number("frozen_turbulence length", length, 0.0)
        self.spectrum, self.modes, self.advection = spectrum, modes, a
        self.min_wavelength = number("frozen_turbulence min_wavelength", min_wavelength, 0.0)
        p, ratio = SPECTRA[spectrum]
        kappa_max = 2.0 * math.pi * ratio * self.length / self.min_wavelength
        self._x_max = kappa_max**2 / (1.0 + kappa_max**2)  # the cut, in the Beta variable
        self._cdf_max = float(betainc(2.5, p - 2.5, self._x_max))

    def draw(self, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One realisation: wave vectors ``k (M, 3)`` 1/m, amplitudes ``a (M, 3)`` m/s, phases ``(M,)``."""
        k, a, phi = self.draw_all([rng])
        return k[0], a[0], phi[0]

    def draw_all(self, rngs: Sequence[np.random.Generator]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One realisation per generator, ``(B, M, 3), (B, M, 3), (B, M)``: each generator's numbers
        drawn in turn, the transforms applied to all at once (elementwise: the same as one by one)."""
        p, ratio = SPECTRA[self.spectrum]
        M, two_pi = self.modes, 2.0 * np.pi
        raw = [(r.uniform(0.0, self._cdf_max, M), r.standard_normal((M, 3)), r.standard_normal((M, 3)),
                r.uniform(0.0, two_pi, M), r.uniform(0.0, two_pi, M)) for r in rngs]  # fmt: skip
        u, n, m, angle, phi = (np.stack(z) for z in zip(*raw, strict=True))
        x = betaincinv(2.5, p - 2.5, u)  # Beta, cut at x_max
        kappa = np.sqrt(x / (1.0 - x))
        n /= np.linalg.norm(n, axis=-1, keepdims=True)  # uniform on the sphere
        k = (kappa / (ratio * self.length))[..., None] * n
        e1 = np.cross(n, m)  # a direction normal to k, then the amplitude uniform in that plane
        e1 /= np.linalg.norm(e1, axis=-1, keepdims=True)
        e2 = np.cross(n, e1)
        a = math.sqrt(6.0 / M) * self.sigma * (np.cos(angle)[..., None] * e1 + np.sin(angle)[..., None] * e2)
        return k, a, phi

    def field(self, dt: float, rngs: Sequence[np.random.Generator]) -> FieldSampler:
        # mode-major, the vehicles last: k (M, 3, B), a (M, 3, B), phi (M, B), summed by csrc/modes.c
        # (each vehicle alone: its wind is the same in any batch or chunk)
        k, a, phi = self.draw_all(rngs)
        return Modes(k.transpose(1, 2, 0), a.transpose(1, 2, 0), phi.T, self.advection).at


class Modes:
    """Fourier modes of ``B`` vehicles, ``sum_m a_m cos(k_m . (x - advection t) + phi_m)``, summed by
    csrc/modes.c (double precision, each vehicle alone): ``k (M, 3, B)`` 1/m, ``a (M, 3, B)`` m/s,
    ``phi (M, B)`` rad, ``advection (3,)`` m/s."""

    def __init__(self, k: np.ndarray, a: np.ndarray, phi: np.ndarray, advection: np.ndarray) -> None:
        self.k, self.a, self.phi = (np.ascontiguousarray(z, dtype=float) for z in (k, a, phi))
        self.advection = np.ascontiguousarray(advection, dtype=float)
        self.M, self.B = self.phi.shape
        if self.k.shape != (self.M, 3, self.B) or self.a.shape != self.k.shape:
            raise ValueError(f"modes of shapes {self.k.shape}, {self.a.shape}, {self.phi.shape}")

    def at(self, t: float, points: np.ndarray, rows: slice | None = None) -> np.ndarray:
        """The sum at ``points (n, P, 3)`` m of vehicles ``rows`` (all: ``None``): ``(n, P, 3)`` m/s."""
        s0, stop, _ = (rows or slice(None)).indices(self.B)
        n, x = stop - s0, np.ascontiguousarray(points, dtype=float)
        if x.ndim != 3 or x.shape[0] != n or x.shape[2] != 3 or not 1 <= x.shape[1] <= 8:
            raise ValueError(f"points of shape {x.shape} for {n} vehicles (need ({n}, P <= 8, 3))")
        out = np.empty_like(x)
        ptr, f = ctypes.c_void_p, 8  # bytes per double: the chunk's first vehicle
        rc = _modes().qn_modes(n, self.M, x.shape[1], self.B, ptr(self.k.ctypes.data + f * s0),
                               ptr(self.a.ctypes.data + f * s0), ptr(self.phi.ctypes.data + f * s0),
                               ptr(self.advection.ctypes.data), ctypes.c_double(t), ptr(x.ctypes.data),
                               ptr(out.ctypes.data))  # fmt: skip
        assert rc == 0
        return out


def kernel_cos(theta: np.ndarray) -> np.ndarray:
    """csrc/modes.c's cosine, elementwise (for its test)."""
    th = np.ascontiguousarray(theta, dtype=float)
    out = np.empty_like(th)
    _modes().qn_cos_n(th.size, ctypes.c_void_p(th.ctypes.data), ctypes.c_void_p(out.ctypes.data))
    return out


@functools.cache
def _modes() -> ctypes.CDLL:
    lib = clib.load("modes", ["-O3", "-fPIC", "-shared", "-std=c99", "-ffp-contract=off"])
    lib.qn_modes.restype = ctypes.c_int
    lib.qn_modes.argtypes = [ctypes.c_int64] * 4 + [ctypes.c_void_p] * 4 + [ctypes.c_double] + [ctypes.c_void_p] * 2
    lib.qn_cos_n.argtypes = [ctypes.c_int64, ctypes.c_void_p, ctypes.c_void_p]
    return lib
