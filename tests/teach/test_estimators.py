"""The learners as scikit-learn estimators, and their options against independent references.

scikit-learn's own estimator checks, clone / Pipeline / GridSearchCV / cross_val_score, and the
options of issue 20 against SGDRegressor / SGDClassifier (averaging, invscaling) or a slow
hand-written reference (normalised rate, pocket).
"""

from __future__ import annotations

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.linear_model import SGDClassifier, SGDRegressor
from sklearn.model_selection import GridSearchCV, cross_val_score
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.utils.estimator_checks import parametrize_with_checks

from huntgather import Perceptron, WidrowHoff
from huntgather.teach.least_squares import RecursiveLeastSquares
from huntgather.teach.rules import RULE_DEFAULTS, make_learner

N_IN, N_UNITS = 4, 2


@parametrize_with_checks([WidrowHoff(), Perceptron(), RecursiveLeastSquares()])
def test_scikit_learn_estimator_checks(estimator, check):
    check(estimator)


def _data(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(0.0, 1.0, (n, N_IN)), rng.normal(0.0, 1.0, (n, N_UNITS))


def _binary(n: int, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    x, _ = _data(n, seed)
    w = np.random.default_rng(seed + 100).normal(size=(N_UNITS, N_IN))
    z = ((x - 0.5) @ w.T > 0).astype(float)
    z[0] = 1.0  # from zero weights the first net input is a tie; see test_rules
    return x, z


def _sk_online(make, x, z, **first_kw):
    """One scikit-learn model per unit, partial_fit one sample at a time, in order."""
    coef, intercept = [], []
    for i in range(z.shape[1]):
        m = make()
        for k in range(len(x)):
            m.partial_fit(x[k : k + 1], z[k : k + 1, i], **(first_kw if k == 0 else {}))
        coef.append(m.coef_.ravel())
        intercept.append(m.intercept_[0])
    return np.array(coef), np.array(intercept)


def test_clone_pipeline_grid_search_and_cross_validation():
    x, z = _data(200)
    y = z[:, 0] + 2.0 * x[:, 0]
    wh = WidrowHoff(eta=0.05, average=True)
    copy = clone(wh)
    assert copy is not wh and copy.get_params() == wh.get_params()
    pipe = make_pipeline(StandardScaler(), WidrowHoff(eta=0.05))
    assert pipe.fit(x, y).predict(x).shape == (200,)
    scores = cross_val_score(WidrowHoff(eta=0.05), x, y, cv=3)
    assert scores.shape == (3,) and np.all(np.isfinite(scores))
    grid = GridSearchCV(WidrowHoff(), {"eta": [0.001, 0.05]}, cv=3).fit(x, y)
    assert grid.best_params_ == {"eta": 0.05}  # one pass at 0.001 barely moves from zero
    xb, zb = _binary(300)
    acc = cross_val_score(Perceptron(eta=0.5), xb, zb[:, 0].astype(int), cv=3)
    assert np.all(acc > 0.6)
    assert 0.0 <= Perceptron().fit(xb, zb).score(xb, zb) <= 1.0


def test_one_unit_takes_a_1d_target_and_any_two_labels():
    x, z = _binary(200)
    two_d = Perceptron().fit(x, z[:, :1])
    one_d = Perceptron().fit(x, z[:, 0])
    np.testing.assert_array_equal(one_d.coef_, two_d.coef_)
    assert one_d.predict(x).shape == (200,) and two_d.predict(x).shape == (200, 1)
    labels = np.where(z[:, 0] == 1.0, "gather", "avoid")
    named = Perceptron().fit(x, labels)
    assert named.classes_.tolist() == ["avoid", "gather"]
    np.testing.assert_array_equal(named.coef_, one_d.coef_)
    assert set(named.predict(x)) <= {"avoid", "gather"}
    first = Perceptron().partial_fit(x[:1], labels[:1], classes=["avoid", "gather"])
    assert first.classes_.tolist() == ["avoid", "gather"]
    with pytest.raises(ValueError, match="Only binary classification"):
        Perceptron().fit(x[:3], ["a", "b", "c"])
    wh = WidrowHoff(eta=0.05).fit(x, z[:, 0])
    assert wh.predict(x).shape == (200,) and wh.coef_.shape == (1, N_IN)


@pytest.mark.parametrize("average", [True, 1, 7, 150])
def test_averaged_widrow_hoff_matches_sgdregressor(average):
    eta = 0.05
    x, z = _data(300)

    def make():
        return SGDRegressor(
            loss="squared_error",
            penalty=None,
            learning_rate="constant",
            eta0=eta,
            shuffle=False,
            average=average,
        )

    sk_coef, sk_intercept = _sk_online(make, x, z)
    ours = WidrowHoff(eta=eta, average=average).partial_fit(x, z)
    np.testing.assert_allclose(ours.coef_, sk_coef, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ours.intercept_, sk_intercept, rtol=0, atol=1e-12)
    plain = WidrowHoff(eta=eta).partial_fit(x, z)
    assert not np.allclose(ours.coef_, plain.coef_)  # the average is not the last weights
    np.testing.assert_array_equal(ours.errors_, plain.errors_)  # it learns by the same steps


def test_averaging_waits_for_its_first_update():
    x, z = _data(20)
    late = WidrowHoff(eta=0.05, average=50).partial_fit(x, z)
    plain = WidrowHoff(eta=0.05).partial_fit(x, z)
    np.testing.assert_array_equal(late.coef_, plain.coef_)  # not averaging yet: the weights


@pytest.mark.parametrize("power_t", [0.25, 0.5, 1.0])
def test_invscaling_matches_sgdregressor(power_t):
    x, z = _data(300)

    def make():
        return SGDRegressor(
            loss="squared_error",
            penalty=None,
            learning_rate="invscaling",
            eta0=0.2,
            power_t=power_t,
            shuffle=False,
        )

    sk_coef, sk_intercept = _sk_online(make, x, z)
    ours = WidrowHoff(eta=0.2, learning_rate="invscaling", power_t=power_t).partial_fit(x, z)
    np.testing.assert_allclose(ours.coef_, sk_coef, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ours.intercept_, sk_intercept, rtol=0, atol=1e-12)


def test_averaged_perceptron_matches_sgdclassifier():
    x, z = _binary(400)

    def make():
        return SGDClassifier(
            loss="perceptron",
            penalty=None,
            learning_rate="constant",
            eta0=0.5,
            shuffle=False,
            average=True,
        )

    # One partial_fit call per unit over all samples (one pass, in order): sklearn 1.9's binary
    # SGDClassifier.partial_fit with average keeps the running intercept only within a call,
    # so sample-by-sample calls would not be the averaged perceptron.
    sk = [make().partial_fit(x, z[:, i].astype(int), classes=[0, 1]) for i in range(N_UNITS)]
    sk_coef = np.vstack([m.coef_ for m in sk])
    sk_intercept = np.concatenate([m.intercept_ for m in sk])
    ours = Perceptron(eta=0.5, average=True).partial_fit(x, z)
    np.testing.assert_allclose(ours.coef_, sk_coef, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ours.intercept_, sk_intercept, rtol=0, atol=1e-12)


def _slow_normalised_lms(x, z, eta):
    """Normalised LMS written out per unit and weight: step η / (1 + Σ x_j²) times the error."""
    w = [[0.0] * x.shape[1] for _ in range(z.shape[1])]
    b = [0.0] * z.shape[1]
    for xk, zk in zip(x.tolist(), z.tolist(), strict=True):
        rate = eta / (1.0 + sum(v * v for v in xk))
        for i in range(len(b)):
            err = zk[i] - (sum(wj * v for wj, v in zip(w[i], xk, strict=True)) + b[i])
            w[i] = [wj + rate * err * v for wj, v in zip(w[i], xk, strict=True)]
            b[i] += rate * err
    return np.array(w), np.array(b)


def test_normalised_rate_matches_a_slow_reference():
    x, z = _data(300)
    x *= np.random.default_rng(3).uniform(0.1, 20.0, (300, 1))  # inputs of very different size
    ref_w, ref_b = _slow_normalised_lms(x, z, 0.5)
    ours = WidrowHoff(eta=0.5, learning_rate="normalised").partial_fit(x, z)
    np.testing.assert_allclose(ours.coef_, ref_w, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ours.intercept_, ref_b, rtol=0, atol=1e-12)
    assert np.all(np.isfinite(ours.coef_))


def _slow_pocket(x, z, eta):
    """Gallant's pocket algorithm per unit: the weights of the longest run of correct outputs."""
    out_w, out_b = [], []
    for i in range(z.shape[1]):
        w, b = np.zeros(x.shape[1]), 0.0
        pocket, run, best = (w.copy(), b), 0, 0
        for xk, zk in zip(x, z[:, i], strict=True):
            v = 1.0 if float(w @ xk) + b > 0 else 0.0
            if v == zk:
                run += 1
                if run > best:
                    pocket, best = (w.copy(), b), run
            else:
                run = 0
                w, b = w + eta * (zk - v) * xk, b + eta * (zk - v)
        out_w.append(pocket[0])
        out_b.append(pocket[1])
    return np.array(out_w), np.array(out_b)


def test_pocket_perceptron_matches_a_slow_reference():
    x, z = _binary(400)
    flip = np.random.default_rng(4).random(z.shape) < 0.1  # not separable: the pocket matters
    z = np.where(flip, 1.0 - z, z)
    ref_w, ref_b = _slow_pocket(x, z, 0.5)
    ours = Perceptron(eta=0.5, pocket=True).partial_fit(x, z)
    np.testing.assert_allclose(ours.coef_, ref_w, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ours.intercept_, ref_b, rtol=0, atol=1e-12)
    assert not np.allclose(ours.coef_, Perceptron(eta=0.5).partial_fit(x, z).coef_)


def test_make_learner_fills_the_paper_defaults_and_checks_once():
    wh = make_learner("widrow-hoff")
    assert isinstance(wh, WidrowHoff) and wh.eta == 0.01 and wh.init == "random"
    lit = make_learner("perceptron-literal", eta=0.2)
    assert isinstance(lit, Perceptron) and lit.rule == "literal" and lit.init == "zero"
    assert RULE_DEFAULTS["perceptron"] == {"init": "zero", "eta": 0.5}
    for bad in (0.0, float("nan"), -1.0, "0.1"):
        with pytest.raises(ValueError, match="eta: expected a finite number > 0"):
            make_learner("perceptron", eta=bad)
    with pytest.raises(ValueError, match="did you mean 'average'"):
        make_learner("widrow-hoff", averge=True)
    with pytest.raises(ValueError, match="no setting 'pocket'"):
        make_learner("widrow-hoff", pocket=True)
    with pytest.raises(ValueError, match="did you mean 'perceptron'"):
        make_learner("perceptorn")
    with pytest.raises(ValueError, match="average must be"):
        make_learner("widrow-hoff", average=-2)
    with pytest.raises(ValueError, match="choose one"):
        make_learner("perceptron", average=True, pocket=True)
    with pytest.raises(ValueError, match="needs a network"):
        make_learner("perceptron", init="network")
    x, z = _data(50)
    a = make_learner("widrow-hoff", eta=0.05, init="zero", average=5).partial_fit(x, z)
    b = WidrowHoff(eta=0.05, average=5).partial_fit(x, z)
    np.testing.assert_array_equal(a.coef_, b.coef_)


def test_random_state_as_scikit_learn_takes_it_or_a_generator():
    x, z = _data(1)
    by_int = WidrowHoff(init="random", random_state=5).fit(x, z)
    by_state = WidrowHoff(init="random", random_state=np.random.RandomState(5)).fit(x, z)
    np.testing.assert_array_equal(by_int.coef_, by_state.coef_)
    gen = WidrowHoff(eta=1e-300, init="random", random_state=np.random.default_rng(5))
    expected = np.random.default_rng(5).uniform(-0.05, 0.05, (N_UNITS, N_IN))
    np.testing.assert_array_equal(gen.fit(x, z).coef_, expected)


@pytest.mark.parametrize("rule", ["widrow-hoff", "perceptron", "least-squares"])
def test_errors_kept_one_sample_at_a_time_are_those_of_one_pass(rule):
    """Every learner's errors_ grows by appending; it equals one pass's errors, row for row."""
    from huntgather.teach.rules import make_learner

    g = np.random.default_rng(3)
    x, z = g.uniform(0, 1, (300, 4)), (g.uniform(0, 1, (300, 2)) > 0.5).astype(float)
    one_by_one, at_once = (make_learner(rule, None, init="zero") for _ in range(2))
    seen = []
    for k in range(len(x)):
        one_by_one.partial_fit(x[k : k + 1], z[k : k + 1])
        seen.append(one_by_one.errors_)
    at_once.partial_fit(x, z)
    assert np.array_equal(one_by_one.errors_, at_once.errors_)
    # what was handed out earlier is not changed by later updates
    assert all(np.array_equal(s, at_once.errors_[: len(s)]) for s in seen)


def test_an_error_trace_grows_past_its_first_buffer():
    from huntgather.teach.online_layer import ErrorTrace

    trace, rows = ErrorTrace(2), np.arange(400.0).reshape(200, 2)
    for k in range(0, 200, 7):
        out = trace.add(rows[k : k + 7])
    assert np.array_equal(out, rows)
