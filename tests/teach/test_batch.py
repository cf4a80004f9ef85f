"""Batched learning equals the learners' own partial_fit, one network and one sample at a time."""

from __future__ import annotations

import numpy as np
import pytest

from huntgather.sim.network import Network
from huntgather.teach.batch import batch_partial_fit
from huntgather.teach.rules import Perceptron, WidrowHoff

INPUTS = ["a", "b", "c", "d"]


def _case(seed: int, n: int, t: int, units: int, inputs: int, binary_x: bool = False):
    rng = np.random.default_rng(seed)
    masks = rng.random((n, units, inputs)) > 0.25
    w0 = np.where(masks, rng.uniform(-0.5, 0.5, (n, units, inputs)), 0.0)
    b0 = rng.uniform(-0.5, 0.5, (n, units))
    if binary_x:
        x = (rng.random((n, t, inputs)) > 0.5).astype(float)
    else:
        x = rng.uniform(0.0, 1.0, (n, t, inputs))
    return rng, masks, w0, b0, x


def _looped(learner_cls, w0, b0, masks, x, z, etas, **kw):
    """The reference: each network's own learner, partial_fit one sample at a time."""
    out_w, out_b, out_e = [], [], []
    units = "linear" if learner_cls is WidrowHoff else "threshold"
    for n in range(w0.shape[0]):
        net = Network(units, INPUTS[: w0.shape[2]], w0[n], b0[n], mask=masks[n])
        learner = learner_cls.from_network(net, eta=float(etas[n]), **kw)
        for k in range(x.shape[1]):
            learner.partial_fit(x[n, k : k + 1], z[n, k : k + 1])
        out_w.append(learner.coef_)
        out_b.append(learner.intercept_)
        out_e.append(learner.errors_)
    return np.array(out_w), np.array(out_b), np.array(out_e)


def test_widrow_hoff_matches_the_learner_per_network() -> None:
    rng, masks, w0, b0, x = _case(1, n=6, t=150, units=2, inputs=4)
    z = rng.uniform(-1.0, 1.0, (6, 150, 2))
    etas = rng.uniform(0.005, 0.05, 6)
    x_before, w_before = x.copy(), w0.copy()
    fit = batch_partial_fit(w0, b0, x, z, "widrow-hoff", etas, masks)
    ref_w, ref_b, ref_e = _looped(WidrowHoff, w0, b0, masks, x, z, etas)
    np.testing.assert_allclose(fit.weights, ref_w, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fit.bias, ref_b, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fit.errors, ref_e, rtol=0, atol=1e-12)
    assert np.all(fit.weights[~masks] == 0.0)
    assert np.array_equal(x, x_before) and np.array_equal(w0, w_before)


@pytest.mark.parametrize("rule", ["standard", "literal"])
@pytest.mark.parametrize("binary_x", [False, True])
def test_perceptron_matches_the_learner_per_network(rule: str, binary_x: bool) -> None:
    rng, masks, w0, b0, x = _case(2, n=5, t=200, units=4, inputs=4, binary_x=binary_x)
    if binary_x:  # the paper's setting: zero start, 0/1 inputs, so exact arithmetic and ties
        w0, b0 = np.zeros_like(w0), np.zeros_like(b0)
    z = (rng.random((5, 200, 4)) > 0.5).astype(float)
    etas = np.full(5, 0.5)
    name = "perceptron" if rule == "standard" else "perceptron-literal"
    fit = batch_partial_fit(w0, b0, x, z, name, 0.5, masks)
    ref_w, ref_b, ref_e = _looped(Perceptron, w0, b0, masks, x, z, etas, rule=rule)
    np.testing.assert_allclose(fit.weights, ref_w, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fit.bias, ref_b, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(fit.errors, ref_e)


def test_one_update_by_hand() -> None:
    """w = 0, θ = 0, x = (1, 2), ζ = 1, η = 0.5: V = 0, so Δw = 0.5 (1, 2) and Δθ = 0.5."""
    fit = batch_partial_fit(
        np.zeros((1, 1, 2)), np.zeros((1, 1)), [[[1.0, 2.0]]], [[[1.0]]], "widrow-hoff", 0.5
    )
    assert fit.weights.tolist() == [[[0.5, 1.0]]]
    assert fit.bias.tolist() == [[0.5]]
    assert fit.errors.tolist() == [[[1.0]]]
    # Now V = 0.5 + 2.5 = 3 > 0 for a threshold unit with target 0: the step is -0.5 x.
    again = batch_partial_fit(fit.weights, fit.bias, [[[1.0, 2.0]]], [[[0.0]]], "perceptron", 0.5)
    assert again.weights.tolist() == [[[0.0, 0.0]]] and again.bias.tolist() == [[0.0]]


def test_shared_mask_and_recurrent_width() -> None:
    """A (U, I) mask is shared by all networks; a recurrent layer just has more input columns."""
    rng = np.random.default_rng(3)
    mask = np.array(
        [[True, False, True, True, False, True], [False, True, True, True, True, False]]
    )
    w0 = np.where(mask, rng.uniform(-1, 1, (3, 2, 6)), 0.0)
    x, z = rng.uniform(0, 1, (3, 40, 6)), rng.uniform(-1, 1, (3, 40, 2))
    shared = batch_partial_fit(w0, np.zeros((3, 2)), x, z, "widrow-hoff", 0.02, mask)
    per_net = batch_partial_fit(
        w0, np.zeros((3, 2)), x, z, "widrow-hoff", 0.02, np.broadcast_to(mask, (3, 2, 6))
    )
    np.testing.assert_array_equal(shared.weights, per_net.weights)
    assert np.all(shared.weights[:, ~mask] == 0.0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"rule": "hebb"}, "unknown rule"),
        ({"eta": 0.0}, "eta"),
        ({"eta": [0.1, 0.1]}, "eta"),
        ({"targets": np.full((3, 5, 2), 0.5), "rule": "perceptron"}, "0/1"),
        ({"inputs": np.full((3, 5, 3), 0.5)}, "inputs must be"),
        ({"targets": np.zeros((3, 4, 2))}, "targets must be"),
        ({"bias": np.zeros((3, 3))}, "bias must be"),
        ({"mask": np.ones((2, 5), dtype=bool)}, "mask must be"),
        ({"inputs": np.full((3, 5, 4), np.nan)}, "NaN"),
    ],
)
def test_bad_input_is_a_value_error(kwargs: dict, message: str) -> None:
    args = {
        "weights": np.zeros((3, 2, 4)),
        "bias": np.zeros((3, 2)),
        "inputs": np.zeros((3, 5, 4)),
        "targets": np.zeros((3, 5, 2)),
    } | kwargs
    with pytest.raises(ValueError, match=message):
        batch_partial_fit(**args)
