"""Jets and trajectories: analytic derivatives against central finite differences."""

from __future__ import annotations

import math

import pytest
import torch

from quadnn import jet
from quadnn.trajectory import TRAJECTORIES, make_trajectory

H = 1e-4  # central differences: truncation ~ H^2 f''' ~ 1e-8, round-off ~ 1e-16 / H ~ 1e-12


def _curve(t: float, w=(1.3, -0.7, 2.1), p=(0.2, 1.0, -0.5)) -> torch.Tensor:
    """A smooth test curve with its exact first two derivatives, (3 orders, 3)."""
    w, p = torch.tensor(w, dtype=torch.float64), torch.tensor(p, dtype=torch.float64)
    s, c = torch.sin(w * t + p), torch.cos(w * t + p)
    return torch.stack([s + 2.0, w * c, -w * w * s])


def _fd(fn, t, order: int) -> torch.Tensor:
    if order == 1:
        return (fn(t + H) - fn(t - H)) / (2 * H)
    return (fn(t + H) - 2 * fn(t) + fn(t - H)) / (H * H)


def test_cross_dot_and_normalize_jets_match_finite_differences():
    b = lambda t: _curve(t, (0.4, 2.2, -1.1), (1.0, -0.3, 0.7))  # noqa: E731
    t = 0.4
    pairs = [
        (lambda s: jet.cross(_curve(s), b(s)), lambda s: torch.linalg.cross(_curve(s)[0], b(s)[0], dim=-1)),
        (lambda s: jet.dot(_curve(s), b(s)), lambda s: (_curve(s)[0] * b(s)[0]).sum()),
        (lambda s: jet.normalize(_curve(s))[0], lambda s: _curve(s)[0] / _curve(s)[0].norm()),
    ]
    for jet_fn, value_fn in pairs:
        j = jet_fn(t)
        torch.testing.assert_close(j[0], value_fn(t), rtol=0, atol=1e-15)
        torch.testing.assert_close(j[1], _fd(value_fn, t, 1), rtol=0, atol=1e-6)  # ~H^2 |f'''| / 6
        torch.testing.assert_close(j[2], _fd(value_fn, t, 2), rtol=0, atol=2e-5)  # 2nd difference: ~1e-16/H^2


@pytest.mark.parametrize("name", sorted(TRAJECTORIES))
def test_trajectory_derivatives_up_to_the_fourth(name):
    traj = make_trajectory(name)
    t = 0.37 if name != "step" else 3.0
    xd, b1d = traj(t)
    assert xd.shape == (5, 3) and b1d.shape == (3, 3)
    for k in range(4):
        torch.testing.assert_close(xd[k + 1], _fd(lambda s, k=k: traj(s)[0][k], t, 1), rtol=0, atol=1e-6)
    for k in range(2):
        torch.testing.assert_close(b1d[k + 1], _fd(lambda s, k=k: traj(s)[1][k], t, 1), rtol=0, atol=1e-8)
    torch.testing.assert_close(b1d[0].norm(), torch.tensor(1.0, dtype=torch.float64))


def test_figure8_and_helix_closed_forms():
    # figure8: x = a sin(w t), y = (a/2) sin(2 w t); at a quarter period x = a, y = 0
    xd, _ = make_trajectory("figure8", size=2.0, period=8.0)(2.0)
    torch.testing.assert_close(xd[0], torch.tensor([2.0, 0.0, 0.0], dtype=torch.float64), rtol=0, atol=1e-15)
    # helix climbs (up = -e3) at climb_rate, with centripetal acceleration r w^2
    xd, _ = make_trajectory("helix", radius=1.5, period=4.0, climb_rate=0.3)(1.0)
    assert xd[1, 2].item() == pytest.approx(-0.3)
    assert xd[2, :2].norm().item() == pytest.approx(1.5 * (2 * math.pi / 4.0) ** 2, rel=1e-14)


def test_batched_trajectory_parameters():
    traj = make_trajectory("lissajous", amplitude=torch.tensor([[1.0, 2.0, 0.0], [0.5, 0.5, 0.1]]))
    xd, b1d = traj(0.5)
    assert xd.shape == (2, 5, 3)
    one = make_trajectory("lissajous", amplitude=(0.5, 0.5, 0.1))(0.5)[0]
    torch.testing.assert_close(xd[1], one, rtol=0, atol=0)


def test_unknown_trajectory_lists_the_known_ones():
    with pytest.raises(KeyError, match="figure8"):
        make_trajectory("figure9")
