"""Recursive least squares against numpy's direct solution of the same problem."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import huntgather as hg
from huntgather.teach.least_squares import RecursiveLeastSquares

INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]


def ridge(x, z, w0, b0, delta, mask):
    """The direct solution, unit by unit: argmin |z - W x1|^2 + |W - W0|^2 / delta over the
    unit's present inputs and its bias."""
    n, cols = x.shape
    w, b = np.zeros((len(w0), cols)), np.zeros(len(w0))
    for u in range(len(w0)):
        keep = np.flatnonzero(mask[u])
        a = np.hstack([x[:, keep], np.ones((n, 1))])
        start = np.append(w0[u, keep], b0[u])
        lhs = a.T @ a + np.eye(len(start)) / delta
        rhs = a.T @ z[:, u] + start / delta
        sol = np.linalg.solve(lhs, rhs)
        w[u, keep], b[u] = sol[:-1], sol[-1]
    return w, b


@settings(max_examples=25)
@given(
    n=st.integers(1, 60),
    seed=st.integers(0, 2**32 - 1),
    delta=st.sampled_from([0.5, 10.0, 100.0]),
)
def test_with_no_forgetting_it_is_the_ridge_solution_of_everything_shown(n, seed, delta):
    rng = np.random.default_rng(seed)
    x = rng.uniform(0, 1, (n, 4))
    z = rng.uniform(-1, 1, (n, 2))
    mask = rng.uniform(size=(2, 4)) < 0.8
    w0 = np.where(mask, rng.uniform(-0.5, 0.5, (2, 4)), 0.0)
    b0 = rng.uniform(-0.5, 0.5, 2)
    start = hg.Network("linear", INPUTS, w0, b0, mask=mask)
    learner = RecursiveLeastSquares(delta=delta, init=start)
    for k in range(n):  # one sample at a time, as a lesson gives them
        learner.partial_fit(x[k : k + 1], z[k : k + 1])
    w, b = ridge(x, z, w0, b0, delta, mask)
    np.testing.assert_allclose(learner.coef_, w, atol=1e-8)
    np.testing.assert_allclose(learner.intercept_, b, atol=1e-8)
    assert np.all(learner.coef_[~mask] == 0.0)


def test_forgetting_weighs_recent_samples_more():
    rng = np.random.default_rng(1)
    x = rng.uniform(0, 1, (400, 4))
    first, second = np.array([1.0, -1.0, 0.5, 0.0]), np.array([-1.0, 1.0, 0.0, 0.5])
    z = np.concatenate([x[:200] @ first, x[200:] @ second])[:, None]
    keep = RecursiveLeastSquares(forgetting=1.0).fit(x, z)
    fade = RecursiveLeastSquares(forgetting=0.95).fit(x, z)
    assert np.abs(fade.coef_[0] - second).max() < 1e-3  # noiseless: the last samples win
    assert np.abs(keep.coef_[0] - second).max() > 0.3  # a compromise of both halves


def test_one_pass_in_a_batch_equals_sample_by_sample():
    rng = np.random.default_rng(2)
    x, z = rng.uniform(0, 1, (50, 4)), rng.uniform(0, 1, (50, 2))
    batch = RecursiveLeastSquares().fit(x, z)
    single = RecursiveLeastSquares()
    for k in range(50):
        single.partial_fit(x[k : k + 1], z[k : k + 1])
    np.testing.assert_array_equal(batch.coef_, single.coef_)
    np.testing.assert_array_equal(batch.errors_, single.errors_)


@pytest.mark.parametrize(
    "params, message",
    [
        ({"forgetting": 0.0}, "forgetting"),
        ({"forgetting": 1.5}, "forgetting"),
        ({"delta": float("nan")}, "delta"),
        ({"delta": -1.0}, "delta"),
    ],
)
def test_bad_settings_are_refused(params, message):
    with pytest.raises(ValueError, match=message):
        RecursiveLeastSquares(**params).partial_fit(np.zeros((1, 4)), np.zeros((1, 2)))


def test_threshold_networks_are_refused_and_nan_data_too():
    with pytest.raises(ValueError, match="linear units"):
        RecursiveLeastSquares.from_network(hg.load_controller("paper-fig4b"))
    with pytest.raises(ValueError, match="NaN"):
        RecursiveLeastSquares().partial_fit(np.full((1, 4), np.nan), np.zeros((1, 2)))


def weighted_ridge(x, z, s, delta):
    """The direct solution with sample weights s: argmin sum_k s_k |z_k - W x1_k|^2 + |W|^2 / delta
    from zero weights, all inputs present."""
    a = np.hstack([x, np.ones((len(x), 1))])
    lhs = (a * s[:, None]).T @ a + np.eye(a.shape[1]) / delta
    sol = np.linalg.solve(lhs, (a * s[:, None]).T @ z)
    return sol[:-1].T, sol[-1]


@settings(max_examples=25)
@given(n=st.integers(1, 60), seed=st.integers(0, 2**32 - 1))
def test_sample_weights_give_the_weighted_ridge_solution(n, seed):
    rng = np.random.default_rng(seed)
    x, z = rng.uniform(0, 1, (n, 4)), rng.uniform(-1, 1, (n, 2))
    s = rng.uniform(0.05, 40.0, n)
    learner = RecursiveLeastSquares(delta=10.0)
    for k in range(n):
        learner.partial_fit(x[k : k + 1], z[k : k + 1], sample_weight=s[k : k + 1])
    w, b = weighted_ridge(x, z, s, 10.0)
    np.testing.assert_allclose(learner.coef_, w, atol=1e-8)
    np.testing.assert_allclose(learner.intercept_, b, atol=1e-8)


def test_sample_weights_agree_with_scikit_learns_weighted_linear_regression():
    from sklearn.linear_model import LinearRegression

    rng = np.random.default_rng(7)
    x = rng.uniform(0, 1, (300, 4))
    z = np.c_[x @ [0.5, -1.0, 0.2, 0.0] + 0.3, x @ [-0.2, 0.1, -1.0, 0.4] + 0.9]
    z += rng.normal(0, 0.2, z.shape)
    s = 1.0 + 30.0 * x[:, :2].max(axis=1)
    ours = RecursiveLeastSquares(delta=1e8).fit(x, z, sample_weight=s)
    theirs = LinearRegression().fit(x, z, sample_weight=s)
    np.testing.assert_allclose(ours.coef_, theirs.coef_, atol=1e-6)
    np.testing.assert_allclose(ours.intercept_, theirs.intercept_, atol=1e-6)
    plain = LinearRegression().fit(x, z)
    assert np.abs(plain.coef_ - theirs.coef_).max() > 1e-3  # the weights do change the fit


def test_weights_of_one_are_the_unweighted_updates_bit_for_bit_and_bad_ones_are_refused():
    rng = np.random.default_rng(3)
    x, z = rng.uniform(0, 1, (50, 4)), rng.uniform(-1, 1, (50, 2))
    plain = RecursiveLeastSquares().fit(x, z)
    ones = RecursiveLeastSquares().fit(x, z, sample_weight=np.ones(50))
    np.testing.assert_array_equal(plain.coef_, ones.coef_)
    np.testing.assert_array_equal(plain.p_, ones.p_)
    for bad in (np.full(50, np.nan), np.full(50, np.inf), np.ones(49), -np.ones(50)):
        with pytest.raises(ValueError, match="sample_weight must be 50 finite numbers >= 0"):
            RecursiveLeastSquares().fit(x, z, sample_weight=bad)


def test_a_sample_of_weight_zero_is_not_learned_and_of_weight_two_counts_twice():
    rng = np.random.default_rng(5)
    x, z = rng.uniform(0, 1, (40, 4)), rng.uniform(-1, 1, (40, 2))
    s = rng.integers(0, 3, 40).astype(float)
    weighted = RecursiveLeastSquares(forgetting=0.97).fit(x, z, sample_weight=s)
    repeated = RecursiveLeastSquares(forgetting=0.97)
    for k in range(40):  # a weight-2 sample shown twice at once is not the same with forgetting;
        if s[k]:  # so compare with lambda = 1 below, and here only that zeros are skipped
            repeated.partial_fit(x[k : k + 1], z[k : k + 1], sample_weight=s[k : k + 1])
    np.testing.assert_array_equal(weighted.coef_, repeated.coef_)
    assert len(weighted.errors_) == 40 and len(repeated.errors_) == int((s > 0).sum())
    twice = np.repeat(np.arange(40), s.astype(int))
    counted = RecursiveLeastSquares().fit(x, z, sample_weight=s)
    shown = RecursiveLeastSquares().fit(x[twice], z[twice])
    np.testing.assert_allclose(counted.coef_, shown.coef_, atol=1e-9)
    np.testing.assert_allclose(counted.intercept_, shown.intercept_, atol=1e-9)
