"""What an estimator is to the flight computer: the :class:`Estimator` protocol and its output.

The flight computer sees the vehicle only through the sensors' measurements ``z`` (a dict by
sensor name, :mod:`quadnn.sensors`); an estimator turns them into the state the controller
flies on. It runs inside the control period (pure batched torch, no Python branches on values),
so it compiles with the controller, and the native loop (quadnn.compiled.native_loop) calls that artifact
through AOTInductor's C interface, which has no proxy executor: an op without a C shim (the
``torch.linalg`` solvers) must be written in elementwise ops, as
:func:`quadnn.estimators.common.whiten` is. It may read the true state ``truth`` only to start, in the
first period (as after alignment on the ground: a filter that starts on the truth, biases from
zero); the ``truth`` estimator is the one exception, and needs no sensor.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol, runtime_checkable

from torch import Tensor

from quadnn.registry import ESTIMATORS as ESTIMATORS  # name -> class (options, sensors, dt, g) with .Options
from quadnn.sensors.protocol import Truth
from quadnn.tree import PyTree


class Estimate(NamedTuple):
    """The flight computer's view of the vehicle at ``t_k`` (batch ``B``)."""

    x: Tensor  # (B, 3) m
    v: Tensor  # (B, 3) m/s
    R: Tensor  # (B, 3, 3)
    Omega: Tensor  # (B, 3) rad/s, body (bias-corrected gyro for the filters)
    a: Tensor  # (B, 3) m/s^2, inertial acceleration (from the accelerometer; the truth's for ``truth``)
    b_gyro: Tensor  # (B, 3) rad/s, the gyro bias estimate (zero without one)
    b_accel: Tensor  # (B, 3) m/s^2, the accelerometer bias estimate (zero without one)
    #: (B, n, n) covariance of the error state [dx, dv, dtheta, db_gyro, db_accel][:n] (n = 0: none)
    P: Tensor


@runtime_checkable
class Estimator(Protocol):
    """A state estimator of ``B`` vehicles.

    ``needs``: the sensor names it reads (a config without one is refused before flight);
    ``covariance``: whether ``Estimate.P`` is its error covariance (then the NEES is logged).
    ``parameters()`` and ``initial_state(batch)`` are pytrees of tensors; ``estimate`` is pure.
    """

    name: str
    needs: tuple[str, ...]
    covariance: bool  # Estimate.P is the error covariance (at least 9 x 9)

    def parameters(self) -> PyTree: ...

    def initial_state(self, batch: int) -> PyTree: ...

    def estimate(self, z: dict[str, Tensor], truth: Truth, state: PyTree, p: PyTree) -> tuple[Estimate, PyTree]: ...
