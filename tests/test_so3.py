"""SO(3) maths against scipy's Rotation (an independent implementation) and algebraic properties."""

from __future__ import annotations

import numpy as np
import torch
from scipy.spatial.transform import Rotation

from quadnn.so3 import euler_to_rotmat, hat, rotmat_to_euler, rotmat_to_rotvec, rotvec_to_rotmat, vee

RNG = np.random.default_rng(3)
W = torch.from_numpy(RNG.normal(size=(64, 3)))


def test_vee_inverts_hat_and_hat_is_the_cross_product():
    y = torch.from_numpy(RNG.normal(size=(64, 3)))
    torch.testing.assert_close(vee(hat(W)), W, rtol=0, atol=0)
    torch.testing.assert_close((hat(W) @ y[..., None])[..., 0], torch.linalg.cross(W, y, dim=-1))
    torch.testing.assert_close(hat(W).transpose(-1, -2), -hat(W), rtol=0, atol=0)


def test_exponential_matches_scipy_and_is_orthonormal():
    angles = torch.cat([W, 1e-9 * W[:4], torch.zeros(1, 3), 3.1 * W[:4] / W[:4].norm(dim=-1, keepdim=True)])
    R = rotvec_to_rotmat(angles)
    ref = Rotation.from_rotvec(angles.numpy()).as_matrix()
    np.testing.assert_allclose(R.numpy(), ref, atol=1e-14)
    eye = torch.eye(3, dtype=torch.float64).expand_as(R)
    torch.testing.assert_close(R.transpose(-1, -2) @ R, eye, rtol=0, atol=1e-14)


def test_logarithm_inverts_exponential_including_zero_and_near_pi():
    unit = W / W.norm(dim=-1, keepdim=True)
    for scale in (1e-10, 1e-3, 0.5, 2.0, np.pi - 1e-4, np.pi - 1e-7):
        w = unit * scale
        torch.testing.assert_close(rotmat_to_rotvec(rotvec_to_rotmat(w)), w, rtol=1e-6, atol=1e-9)


def test_euler_angles_round_trip_and_match_scipy_zyx():
    e = torch.from_numpy(RNG.uniform([-3, -1.5, -3], [3, 1.5, 3], size=(64, 3)))
    R = euler_to_rotmat(e)
    ref = Rotation.from_euler("ZYX", e.numpy()[:, ::-1]).as_matrix()  # yaw, pitch, roll intrinsic
    np.testing.assert_allclose(R.numpy(), ref, atol=1e-14)
    torch.testing.assert_close(rotmat_to_euler(R), e, rtol=0, atol=1e-12)


def test_batched_equals_looped():
    R = rotvec_to_rotmat(W)
    looped = torch.stack([rotvec_to_rotmat(w) for w in W])
    # ATen runs sin/cos/sqrt of a 64-long tensor in its vectorised (Sleef) loop and of one
    # vehicle's scalars in the scalar tail; on some CPUs (this AVX-512 box) they round apart by
    # an ulp or two: 4.4e-16 seen on entries |R_ij| <= 1, so 1e-15 (~4.5 ulp at 1) bounds it
    torch.testing.assert_close(R, looped, rtol=0, atol=1e-15)
    assert rotvec_to_rotmat(W[0]).shape == (3, 3)  # batch shape ()
