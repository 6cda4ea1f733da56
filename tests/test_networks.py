"""Adaptive networks: activation derivatives vs autograd, update laws vs hand-derived values, projection bound."""

from __future__ import annotations

import dataclasses
import math

import pytest
import torch

from quadnn import tree
from quadnn.nn import ARCHITECTURES, make_approximator
from quadnn.nn.activations import ACTIVATIONS, make_activation
from quadnn.nn.adaptive import MLP, MLPState, project, retract
from quadnn.nn.approximator import frobenius
from quadnn.params import ConfigError, NetworkParams, NetworksParams


@pytest.mark.parametrize("name", sorted(ACTIVATIONS))
def test_activation_derivative_matches_autograd(name):
    z = torch.linspace(-6, 6, 241, dtype=torch.float64, requires_grad=True)
    s, ds = make_activation(name)(z)
    (grad,) = torch.autograd.grad(s.sum(), z)  # independent reference for s'
    torch.testing.assert_close(ds.detach(), grad, rtol=0, atol=1e-14)


def test_paper_sigmoid_bounds():
    s, ds = make_activation("sigmoid")(torch.linspace(-20, 20, 401, dtype=torch.float64))
    assert s.max() <= 1 and ds.max() <= 0.25 + 1e-16  # |sigma| <= 1, |sigma'| <= 1/4 (appendix)


def _mlp(n_in, hidden, n_out, activation="sigmoid", **gains) -> MLP:
    return MLP(NetworkParams(activation=activation, hidden=hidden, **gains), n_in, n_out)


def _advance(net, state, x, a, dt):
    """One period of the protocol: forward, projected rates, Euler step."""
    _, cache = net.forward(x, state)
    return net.step(state, net.rates(x, a, cache, state, net.gains()), torch.tensor(dt), net.gains())


def test_update_laws_match_hand_computation_for_a_tiny_network():
    # N1 = 1, N2 = 1, N3 = 1: every term of eqs. Wdot, Vdot by hand, sigmoid
    net = _mlp(1, 1, 1, gamma_w=2.0, gamma_v=3.0, kappa=0.1, W_max=1e3, V_max=1e3)
    state = MLPState(
        torch.tensor([[0.5], [-1.2]], dtype=torch.float64), torch.tensor([[0.3], [0.7]], dtype=torch.float64)
    )
    x = torch.tensor([1.0, 0.4], dtype=torch.float64)
    a = torch.tensor([0.25], dtype=torch.float64)
    out, h = net.forward(x, state)
    z = 0.3 + 0.7 * 0.4
    s = 1 / (1 + math.exp(-z))
    ds = s * (1 - s)
    assert out.item() == pytest.approx(0.5 - 1.2 * s, rel=1e-15)  # W^T [1, s]
    dW, dV = net.rates(x, a, h, state, net.gains()).as_state()
    dW_hand = [-2.0 * (1.0 * 0.25 + 0.1 * 0.5), -2.0 * ((s - ds * z) * 0.25 + 0.1 * -1.2)]
    back = ds * (-1.2 * 0.25)
    dV_hand = [-3.0 * (1.0 * back + 0.1 * 0.3), -3.0 * (0.4 * back + 0.1 * 0.7)]
    torch.testing.assert_close(dW[:, 0], torch.tensor(dW_hand, dtype=torch.float64), rtol=1e-14, atol=0)
    torch.testing.assert_close(dV[:, 0], torch.tensor(dV_hand, dtype=torch.float64), rtol=1e-14, atol=0)


def test_sigma_modification_decays_weights_geometrically_when_errors_vanish():
    net = _mlp(6, 8, 3, gamma_w=4.0, gamma_v=2.0, kappa=0.5)
    W, V = net.initial_state([torch.Generator().manual_seed(1)])
    state = W0, V0 = MLPState(torch.full_like(W, 0.2), V)
    x = torch.randn(1, 7, dtype=torch.float64, generator=torch.Generator().manual_seed(2))
    dt = 1e-3
    for _ in range(100):
        state = _advance(net, state, x, torch.zeros(1, 3, dtype=torch.float64), dt)
    torch.testing.assert_close(state.W, W0 * (1 - dt * 0.5 * 4.0) ** 100, rtol=1e-12, atol=0)
    torch.testing.assert_close(state.V, V0 * (1 - dt * 0.5 * 2.0) ** 100, rtol=1e-12, atol=0)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(ARCHITECTURES))
def test_projection_keeps_the_bound_at_every_step_under_adversarial_errors(name):
    # every registered architecture: huge random errors drive the weights into their bounds,
    # which must hold after every step (weight norms as the architecture reports them)
    gen = torch.Generator().manual_seed(7)
    cls = ARCHITECTURES[name].Params
    wanted = {"gamma_w": 50.0, "gamma_v": 50.0, "kappa": 0.0, "W_max": 2.0, "V_max": 3.0}
    params = cls(**{k: v for k, v in wanted.items() if k in {f.name for f in dataclasses.fields(cls)}})
    net = make_approximator(params, 6, 3)
    state = net.initial_state([torch.Generator().manual_seed(s) for s in range(32)])
    bound = {"W": 2.0, "V": 3.0}  # by the first letter of the weight's name
    hit = {k[0]: False for k in net.weight_norms(state)}
    for _ in range(2000):
        x = torch.cat([torch.ones(32, 1), 5 * torch.randn(32, 6, generator=gen)], -1).double()
        a = 100 * torch.randn(32, 3, generator=gen, dtype=torch.float64)  # huge, random errors
        state = _advance(net, state, x, a, 1e-2)
        for k, n in net.weight_norms(state).items():
            assert torch.all(n <= bound[k[0]] * (1 + 1e-12)), k
            hit[k[0]] |= bool((n > bound[k[0]] * (1 - 1e-6)).any())
    assert all(hit.values())  # the bounds were reached, so the projection was exercised
    assert all(not t.requires_grad and t.grad_fn is None for t in tree.flatten(state)[0])  # no autograd graph


def test_projection_removes_only_the_outward_normal_component():
    Z = torch.tensor([[3.0, 4.0]], dtype=torch.float64)  # ||Z|| = 5 = bound
    dZ = torch.tensor([[1.0, 1.0]], dtype=torch.float64)  # outward: <Z, dZ> = 7 > 0
    p = project(Z, dZ, 5.0)
    assert (Z * p).sum().item() == pytest.approx(0.0, abs=1e-15)  # tangent
    torch.testing.assert_close(p, dZ - 7 / 25 * Z)
    inward = -dZ
    torch.testing.assert_close(project(Z, inward, 5.0), inward, rtol=0, atol=0)  # untouched
    torch.testing.assert_close(project(Z / 2, dZ, 5.0), dZ, rtol=0, atol=0)  # interior: untouched


def test_batched_network_equals_looped():
    gens = [torch.Generator().manual_seed(s) for s in range(5)]
    net = _mlp(6, 4, 3)
    state = net.initial_state(gens)
    g = torch.Generator().manual_seed(11)
    x = torch.randn(5, 7, dtype=torch.float64, generator=g)
    a = torch.randn(5, 3, dtype=torch.float64, generator=g)
    out, h = net.forward(x, state)
    dW, dV = net.rates(x, a, h, state, net.gains()).as_state()
    # torch's reduction kernels may sum a batch of 5 and a batch of 1 in different orders: a few
    # ulps (rtol 1e-14 ~ 45 ulps), nothing more
    tol = {"rtol": 1e-14, "atol": 1e-15}
    for i in range(5):
        single = net.initial_state([torch.Generator().manual_seed(i)])
        o, hi = net.forward(x[i : i + 1], single)
        w, v = net.rates(x[i : i + 1], a[i : i + 1], hi, single, net.gains()).as_state()
        torch.testing.assert_close(o[0], out[i], **tol)
        torch.testing.assert_close(w[0], dW[i], **tol)
        torch.testing.assert_close(v[0], dV[i], **tol)


def test_an_unknown_network_key_fails_naming_the_allowed_ones():
    # +network.position.hidden2=5 on the paper's mlp: the key is named with the allowed ones
    with pytest.raises(ConfigError, match=r"network\.position\.hidden2: not a key of architecture 'mlp'; allowed \["):
        NetworksParams(position={**NetworksParams().position, "hidden2": 5}).resolve()
    with pytest.raises(ConfigError, match=r"network\.attitude\.architecture = 'cnn': allowed \[.*'mlp'"):
        NetworksParams(attitude={"architecture": "cnn"}).resolve()


def test_unknown_activation_lists_the_known_ones():
    with pytest.raises(KeyError, match="sigmoid"):
        make_activation("relu6")


def test_factored_laws_equal_the_projected_laws_on_the_matrices():
    # the MLP keeps its rates as alpha Z + beta u v^T (quadnn.nn.adaptive.RankOneRate); the
    # reference is docs/model.md section 4 written on the matrices: project(), Euler, retract().
    # Half the vehicles start on their bounds with the rate pointing out (projection active) and
    # the step is long enough to leave the ball (retraction active). Same sums in another order:
    # rtol 1e-13 (~450 ulp) on O(1) entries
    B, dt = 8, 0.05
    net = _mlp(6, 10, 3, gamma_w=5.0, gamma_v=3.0, kappa=0.01, W_max=2.0, V_max=3.0)
    g = torch.Generator().manual_seed(3)
    W = torch.randn(B, 11, 3, dtype=torch.float64, generator=g)
    V = torch.randn(B, 7, 10, dtype=torch.float64, generator=g)
    on = torch.arange(B) % 2 == 0
    W = torch.where(on[:, None, None], W / frobenius(W)[:, None, None] * 2.0, 0.1 * W)
    V = torch.where(on[:, None, None], V / frobenius(V)[:, None, None] * 3.0, 0.1 * V)
    state = MLPState(W, V)
    x = torch.cat([torch.ones(B, 1), torch.randn(B, 6, generator=g)], -1).double()
    dx = torch.cat([torch.zeros(B, 1), torch.randn(B, 6, generator=g)], -1).double()
    a = 3 * torch.randn(B, 3, dtype=torch.float64, generator=g)
    _, h = net.forward(x, state)
    gains = net.gains()
    rates = net.rates(x, a, h, state, gains)

    lin = torch.cat([torch.ones(B, 1, dtype=torch.float64), h.s - h.ds * h.z], -1)
    dW_ref = project(W, -5.0 * (lin[:, :, None] * a[:, None, :] + 0.01 * W), 2.0)
    back = h.ds * (W[:, 1:, :] @ a[:, :, None])[..., 0]
    dV_ref = project(V, -3.0 * (x[:, :, None] * back[:, None, :] + 0.01 * V), 3.0)
    tol = {"rtol": 1e-13, "atol": 1e-13}
    dW, dV = rates.as_state()
    torch.testing.assert_close(dW, dW_ref, **tol)
    torch.testing.assert_close(dV, dV_ref, **tol)
    assert bool((rates.W.alpha != -5.0 * 0.01).any()) and bool((rates.V.alpha != -3.0 * 0.01).any())  # projected

    nxt = net.step(state, rates, torch.tensor(dt), gains)
    W_ref, V_ref = retract(W + dt * dW_ref, 2.0), retract(V + dt * dV_ref, 3.0)
    torch.testing.assert_close(nxt.W, W_ref, **tol)
    torch.testing.assert_close(nxt.V, V_ref, **tol)
    assert bool((frobenius(W + dt * dW_ref) > 2.0 * (1 + 1e-9)).any())  # the retraction acted
    assert bool(((frobenius(nxt.W) - 2.0).abs() < 1e-12).any())

    sigma = torch.cat([torch.ones(B, 1, dtype=torch.float64), h.s], -1)
    dz = (x[:, :, None] * dV_ref).sum(-2) + (dx[:, :, None] * V).sum(-2)
    est_ref = (sigma[:, :, None] * dW_ref).sum(-2) + ((h.ds * dz)[:, :, None] * W[:, 1:, :]).sum(-2)
    torch.testing.assert_close(net.estimate_rate(x, dx, h, state, rates), est_ref, **tol)
