"""Linear separability by LP, against known cases and scikit-learn's Perceptron."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sklearn.linear_model import Perceptron

from huntgather.experiments.separability import separate, separate_units

CORNERS = np.array([[0, 0], [0, 1], [1, 0], [1, 1]], dtype=float)


def test_and_is_separable_and_xor_is_not():
    and_ = separate(CORNERS, np.array([0, 0, 0, 1]))
    assert and_.separable and and_.wrong == 0
    xor = separate(CORNERS, np.array([0, 1, 1, 0]))
    assert not xor.separable and xor.wrong >= 1
    assert xor.violation > 0.5


def test_an_input_shown_with_both_targets_is_a_conflict():
    x = np.array([[0.2, 0.3], [0.2, 0.3], [0.9, 0.9]])
    out = separate(x, np.array([0, 1, 1]))
    assert out.conflicts == 1 and not out.separable


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_the_verdict_agrees_with_a_perceptron_trained_to_convergence(seed):
    rng = np.random.default_rng(seed)
    x = rng.uniform(0, 1, size=(60, 3))
    w, b = rng.normal(size=3), rng.normal()
    score = x @ w + b
    keep = np.abs(score) > 0.05  # a margin, so the perceptron converges quickly
    x, z = x[keep], (score[keep] > 0).astype(int)
    flipped = rng.random() < 0.5 and len(z) > 2
    if flipped:
        z = z.copy()
        z[np.argmax(score[keep])] = 0  # the surest positive flipped: mostly not separable
    verdict = separate(x, z)
    if len(set(z)) < 2 or not flipped:
        assert verdict.separable  # separable by construction
    if len(set(z)) < 2:
        return
    clf = Perceptron(max_iter=5000, tol=None, shuffle=False, eta0=1.0).fit(x, z)
    if clf.score(x, z) == 1.0:
        assert verdict.separable  # a perceptron that fits proves it
    if verdict.separable:  # and a verdict of separable shows its own separating plane
        sides = (x @ verdict.weights + verdict.bias > 0).astype(int)
        np.testing.assert_array_equal(sides, z)


def test_every_unit_gets_its_verdict_and_bad_targets_are_refused():
    zeta = np.array([[0, 0], [0, 1], [1, 1], [1, 0]], dtype=float)
    left, right = separate_units(CORNERS, zeta)
    assert left.separable and not right.separable
    with pytest.raises(ValueError, match="0 or 1"):
        separate(CORNERS, np.array([0, 0.5, 1, 1]))
