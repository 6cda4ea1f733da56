"""Every architecture's rates against independent derivatives; the deep and RBF networks' own checks.

- ``estimate_rate`` (``d Delta_bar/dt``, which enters ``dA``) against a central finite difference
  of ``forward`` along the input's rate and the weights' rates: O(h^2) error, h = 1e-5 on O(1)
  values gives ~1e-10; the tolerance 1e-7 leaves room for the activations' curvature.
- The deep network's laws against autograd: with ``kappa = 0`` and bounds far away, each layer's
  rate must be ``-gamma * d(a^T Delta_bar)/dV_j`` (Patil et al. 2022), to round-off (1e-12).
"""

from __future__ import annotations

import dataclasses

import pytest
import torch

from quadnn import tree
from quadnn.controllers import make_controller
from quadnn.nn import ARCHITECTURES, make_approximator
from quadnn.nn.approximator import rate_tensors
from quadnn.nn.rbf import sobol_centres
from quadnn.params import ConfigError, ControllerParams, NetworksParams, Vehicle, resolve_network

N_IN, N_OUT, B = 6, 3, 4


def _moved(net, seed=0):
    """A state with every weight away from its start (a few periods of random errors)."""
    g = torch.Generator().manual_seed(seed)
    state = net.initial_state([torch.Generator().manual_seed(s) for s in range(B)])
    for _ in range(20):
        x = torch.cat([torch.ones(B, 1), torch.randn(B, N_IN, generator=g)], -1).double()
        a = torch.randn(B, N_OUT, generator=g, dtype=torch.float64)
        _, cache = net.forward(x, state)
        state = net.step(state, net.rates(x, a, cache, state, net.gains()), torch.tensor(0.05), net.gains())
    return state


ADAPTED = [a for a in sorted(ARCHITECTURES) if a != "none"]  # "none" adapts nothing (tested below)


def test_architecture_none_estimates_zero_and_holds_nothing():
    net = make_approximator(ARCHITECTURES["none"].Params(), N_IN, N_OUT)
    x = torch.randn(B, N_IN + 1, dtype=torch.float64)
    out, cache = net.forward(x, net.initial_state([torch.Generator()] * B))
    assert out.shape == (B, N_OUT) and not out.any()
    assert net.initial_state([torch.Generator()]) == () and net.weight_norms(()) == {}
    assert not net.estimate_rate(x, x, cache, (), net.rates(x, x[:, :N_OUT], cache, (), net.gains())).any()
    with pytest.raises(ConfigError, match="gamma_w"):  # the adaptive keys are not its keys
        resolve_network({"architecture": "none", "gamma_w": 1.0}, "network.attitude")


@pytest.mark.parametrize("name", ADAPTED)
def test_estimate_rate_is_the_time_derivative_of_the_estimate(name):
    net = make_approximator(ARCHITECTURES[name].Params(), N_IN, N_OUT)
    state = _moved(net)
    g = torch.Generator().manual_seed(5)
    x = torch.cat([torch.ones(B, 1), torch.randn(B, N_IN, generator=g)], -1).double()
    dx = torch.cat([torch.zeros(B, 1), torch.randn(B, N_IN, generator=g)], -1).double()  # the leading 1 is constant
    a = torch.randn(B, N_OUT, generator=g, dtype=torch.float64)
    out, cache = net.forward(x, state)
    rates = net.rates(x, a, cache, state, net.gains())
    analytic = net.estimate_rate(x, dx, cache, state, rates)
    h = 1e-5
    dense = tree.flatten(rate_tensors(rates))[0]
    shifted = lambda s: tree.unflatten(  # noqa: E731
        [w + s * h * r for w, r in zip(tree.flatten(state)[0], dense, strict=True)],
        tree.flatten(state)[1],
    )
    fd = (net.forward(x + h * dx, shifted(1))[0] - net.forward(x - h * dx, shifted(-1))[0]) / (2 * h)
    assert float(analytic.abs().max()) > 1e-3  # the rate is not trivially zero
    torch.testing.assert_close(analytic, fd, rtol=1e-7, atol=1e-7)


@pytest.mark.parametrize("hidden", [(5, 4), (3, 6, 2)])
def test_deep_laws_are_the_layerwise_gradients_of_the_error_weighted_output(hidden):
    p = ARCHITECTURES["deep"].Params(hidden=hidden, gamma_w=2.0, gamma_v=3.0, kappa=0.0, W_max=1e6, V_max=1e6)
    net = make_approximator(p, N_IN, N_OUT)
    state = _moved(net, seed=1)
    g = torch.Generator().manual_seed(9)
    x = torch.cat([torch.ones(B, 1), torch.randn(B, N_IN, generator=g)], -1).double()
    a = torch.randn(B, N_OUT, generator=g, dtype=torch.float64)
    leaves = [w.clone().requires_grad_(True) for w in tree.flatten(state)[0]]
    with torch.enable_grad():
        est, _ = net.forward(x, tree.unflatten(leaves, tree.flatten(state)[1]))
        grads = torch.autograd.grad((a * est).sum(), leaves)
    out, cache = net.forward(x, state)
    rates = tree.flatten(rate_tensors(net.rates(x, a, cache, state, net.gains())))[0]
    gains = [3.0] * len(hidden) + [2.0]  # V_1 .. V_L, then W
    assert len(rates) == len(gains)
    for r, gr, gam in zip(rates, grads, gains, strict=True):
        torch.testing.assert_close(r, -gam * gr, rtol=1e-12, atol=1e-14)


def test_deep_logs_every_layer_and_the_adaptive_controller_names_the_columns():
    nets = NetworksParams(position={"architecture": "deep", "hidden": [6, 5, 4]}, attitude={"architecture": "deep"})
    ctrl = make_controller(Vehicle(), ControllerParams(), nets)
    assert ctrl.log_columns() == (
        "norm_V1_1", "norm_V2_1", "norm_V3_1", "norm_W1", "norm_V1_2", "norm_V2_2", "norm_W2",
    )  # fmt: skip
    state = ctrl.initial_state([0, 1])
    assert [tuple(V.shape) for V in state.position.V] == [(2, 7, 6), (2, 7, 5), (2, 6, 4)]  # (n_{j-1} + 1, n_j)
    assert tuple(state.position.W.shape) == (2, 5, 3)


@pytest.mark.parametrize(
    "node,words",
    [
        ({"architecture": "deep", "hidden": [8]}, r"network\.position\.hidden = \(8,\): must be a list of at least 2"),
        ({"architecture": "deep", "hidden": [8, 0]}, r"network\.position\.hidden = \(8, 0\): must be .*>= 1"),
        ({"architecture": "deep", "centres": 5}, r"network\.position\.centres: not a key of architecture 'deep'"),
        ({"architecture": "rbf", "hidden": 5}, r"network\.position\.hidden: not a key of architecture 'rbf'"),
        ({"architecture": "rbf", "width": 0.0}, r"network\.position\.width = 0\.0: must be a finite number > 0"),
        ({"architecture": "rbf", "centres": 2.5}, r"network\.position\.centres = 2\.5: must be an integer"),
    ],
)
def test_each_architecture_checks_its_own_keys(node, words):
    with pytest.raises(ConfigError, match=words):
        resolve_network(node, "network.position")


def test_rbf_centres_fill_the_box_and_the_basis_is_gaussian():
    c = sobol_centres(64, 6, 3.0)
    assert c.shape == (64, 6) and float(c.abs().max()) <= 3.0
    assert float(c.min()) == -3.0  # Sobol's first point is the origin of [0, 1)^d: the box's corner
    torch.testing.assert_close(c, sobol_centres(64, 6, 3.0), rtol=0, atol=0)  # fixed, not seeded
    net = make_approximator(dataclasses.replace(ARCHITECTURES["rbf"].Params(), centres=4, width=0.5), 2, 1)
    x = torch.tensor([[1.0, 0.3, -0.2]], dtype=torch.float64)
    _, cache = net.forward(x, net.initial_state([torch.Generator()]))
    d2 = ((x[0, 1:] - net.centres) ** 2).sum(-1)
    torch.testing.assert_close(cache.phi[0], torch.cat([torch.ones(1), torch.exp(-d2 / (2 * 0.5**2))]).double())
