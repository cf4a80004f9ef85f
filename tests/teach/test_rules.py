"""Online learners against scikit-learn references, the mask, convergence, and ``train``."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from sklearn.linear_model import Perceptron as SkPerceptron
from sklearn.linear_model import SGDRegressor

import huntgather
from huntgather import Network, Perceptron, WidrowHoff, train

N_IN, N_UNITS = 5, 3


def _data(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(0.0, 1.0, (n, N_IN)), rng.normal(0.0, 1.0, (n, N_UNITS))


def _sk_online(model_factory, x: np.ndarray, z: np.ndarray, **first_kw):
    """One scikit-learn model per unit, partial_fit one sample at a time, in order."""
    models = []
    for i in range(z.shape[1]):
        m = model_factory()
        for k in range(x.shape[0]):
            m.partial_fit(x[k : k + 1], z[k : k + 1, i], **(first_kw if k == 0 else {}))
        models.append(m)
    coef = np.vstack([m.coef_.reshape(1, -1) for m in models])
    return coef, np.concatenate([m.intercept_ for m in models])


def test_widrow_hoff_matches_sgdregressor():
    # sklearn's squared_error loss is ½(y − p)², gradient p − y, and its constant-rate step is
    # w += −η(p − y)x, b += −η(p − y): exactly our η(ζ − V)x with no extra scaling. average=False
    # and penalty=None keep wscale at 1; power_t is unused with learning_rate="constant";
    # partial_fit makes a single pass over its (one-sample) batch. SGDRegressor.partial_fit has
    # no coef_init: it starts from zeros, which we check before comparing.
    eta = 0.05
    x, z = _data(300)

    def make():
        return SGDRegressor(
            loss="squared_error",
            penalty=None,
            learning_rate="constant",
            eta0=eta,
            shuffle=False,
            average=False,
            fit_intercept=True,
        )

    first = make().partial_fit(x[:1], z[:1, 0])
    assert np.allclose(first.coef_, eta * z[0, 0] * x[0], atol=0, rtol=1e-15)
    sk_coef, sk_intercept = _sk_online(make, x, z)
    ours = WidrowHoff(eta=eta).partial_fit(x, z)
    assert ours.coef_.dtype == np.float64
    np.testing.assert_allclose(ours.coef_, sk_coef, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ours.intercept_, sk_intercept, rtol=0, atol=1e-12)
    assert ours.n_updates_ == 300 and ours.errors_.shape == (300, N_UNITS)
    np.testing.assert_allclose(ours.errors_[0], z[0])  # error before the first update, V = 0


def _perceptron_data(n: int, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    x, _ = _data(n, seed)
    w = np.random.default_rng(seed + 100).normal(size=(N_UNITS, N_IN))
    z = ((x - 0.5) @ w.T > 0).astype(float)
    z[0] = 1.0  # see test_perceptron_matches_sklearn
    return x, z


def test_perceptron_matches_sklearn():
    # sklearn codes class 1 as y = +1 and class 0 as y = −1 and, when y(w·x + b) <= 0, steps
    # w += η y x, b += η y. Ours steps η(ζ − V)x; on a mistake V = 1 − ζ so ζ − V = 2ζ − 1 = y:
    # the same step. They differ only on an exact tie (net input 0) with ζ = 0, which sklearn
    # counts as a mistake and we do not (Heaviside(0) = 0 = ζ). From zero weights every first
    # net input is a tie, so the first sample has ζ = 1 for every unit (both then step +ηx);
    # afterwards continuous inputs make ties have probability 0, which we also check.
    eta = 0.5
    x, z = _perceptron_data(400)
    sk_coef, sk_intercept = _sk_online(
        lambda: SkPerceptron(penalty=None, eta0=eta, shuffle=False, fit_intercept=True),
        x,
        z.astype(int),
        classes=np.array([0, 1]),
    )
    ours = Perceptron(eta=eta)
    for k in range(x.shape[0]):
        if k > 0:
            assert np.all(ours.decision_function(x[k : k + 1]) != 0.0)
        ours.partial_fit(x[k : k + 1], z[k : k + 1])
    np.testing.assert_allclose(ours.coef_, sk_coef, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ours.intercept_, sk_intercept, rtol=0, atol=1e-12)
    batch = Perceptron(eta=eta).fit(x, z)
    np.testing.assert_array_equal(batch.coef_, ours.coef_)
    assert np.abs(ours.errors_).sum() > 0  # it did learn something


def test_perceptron_tie_differs_from_sklearn_as_documented():
    x, z = np.array([[0.4, 0.7]]), np.array([[0.0]])
    ours = Perceptron(eta=0.5).partial_fit(x, z)  # net input 0 -> V = 0 = ζ: no update
    assert np.all(ours.coef_ == 0.0) and np.all(ours.intercept_ == 0.0)
    sk = SkPerceptron(penalty=None, eta0=0.5, shuffle=False)
    sk.partial_fit(x, [0], classes=[0, 1])  # y(w·x + b) = 0 <= 0 counts as a mistake
    np.testing.assert_allclose(sk.coef_, -0.5 * x)
    np.testing.assert_allclose(sk.intercept_, [-0.5])


@pytest.mark.parametrize(
    "make",
    [lambda: WidrowHoff(eta=0.05, init="random", random_state=3), lambda: Perceptron(eta=0.5)],
)
def test_mask_keeps_absent_connections_zero(make):
    x, _ = _data(200, seed=4)
    z = (x[:, :N_UNITS] > 0.5).astype(float)
    mask = np.random.default_rng(5).random((N_UNITS, N_IN)) < 0.5
    mask[0, 0], mask[0, 1] = True, False
    learner = make()
    learner.mask = mask
    start = learner.partial_fit(x[:0], z[:0]).coef_.copy()
    assert np.all(start[~mask] == 0.0)
    learner.fit(x, z)
    assert np.all(learner.coef_[~mask] == 0.0)
    assert np.all(learner.coef_[mask] != start[mask])


def test_random_init_is_reproducible_and_small():
    a = WidrowHoff(init="random", init_scale=0.05, random_state=7).fit(*_data(1))
    b = WidrowHoff(init="random", init_scale=0.05, random_state=7).fit(*_data(1))
    np.testing.assert_array_equal(a.coef_, b.coef_)
    start = WidrowHoff(eta=1e-300, init="random", random_state=7).fit(*_data(1))
    assert np.all(np.abs(start.coef_) <= 0.05) and np.any(start.coef_ != 0.0)


def test_perceptron_converges_on_separable_data():
    rng = np.random.default_rng(8)
    x = rng.uniform(-1.0, 1.0, (200, 2))
    margin = x @ np.array([1.0, -2.0]) + 0.2
    keep = np.abs(margin) > 0.1
    x, z = x[keep], (margin[keep] > 0).astype(float)[:, None]
    p = Perceptron(eta=0.5)
    for _ in range(50):
        p.partial_fit(x, z)
        if np.all(p.predict(x) == z):
            break
    assert np.all(p.predict(x) == z)
    assert p.n_updates_ <= 50 * len(x)


def test_literal_rule_never_lowers_a_weight():
    rng = np.random.default_rng(9)
    x = rng.uniform(0.0, 1.0, (300, N_IN))
    z = rng.integers(0, 2, (300, N_UNITS)).astype(float)
    p = Perceptron(eta=0.5, rule="literal")
    previous = np.zeros((N_UNITS, N_IN))
    for k in range(len(x)):
        p.partial_fit(x[k : k + 1], z[k : k + 1])
        assert np.all(p.coef_ >= previous)
        previous = p.coef_.copy()
    assert np.any(p.coef_ > 0.0)
    standard = Perceptron(eta=0.5).fit(x, z)
    assert np.any(standard.coef_ < 0.0)


@pytest.mark.parametrize("eta", [0.0, -0.1, float("nan"), float("inf"), "0.1", True])
def test_bad_eta_is_rejected(eta):
    with pytest.raises(ValueError, match="eta"):
        WidrowHoff(eta=eta).fit(*_data(3))


def test_bad_shapes_and_values_are_rejected():
    x, z = _data(4)
    learner = WidrowHoff().fit(x, z)
    with pytest.raises(ValueError, match="X has 4 features, but WidrowHoff is expecting 5"):
        learner.partial_fit(x[:, :4], z)
    with pytest.raises(ValueError, match=r"Z must be \(4, 3\)"):
        learner.partial_fit(x, z[:, :2])
    bad = x.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match="Input X contains NaN"):
        WidrowHoff().fit(bad, z)
    with pytest.raises(ValueError, match="Input y contains infinity"):
        WidrowHoff().fit(x, np.full_like(z, np.inf))
    with pytest.raises(ValueError, match="0/1"):
        Perceptron().fit(x, z)
    with pytest.raises(ValueError, match="standard, literal"):
        Perceptron(rule="hebb").fit(x, (z > 0).astype(float))


def _linear_net() -> Network:
    mask = np.ones((2, 4), dtype=bool)
    mask[0, 3] = mask[1, 0] = False
    w = np.where(mask, 0.1, 0.0)
    return Network("linear", ["a", "b", "c", "d"], w, [0.2, -0.2], mask, name="lin")


def test_train_returns_a_new_network_matching_the_learner():
    net = _linear_net()
    before = net.copy()
    rng = np.random.default_rng(10)
    x, z = rng.uniform(0, 1, (100, 4)), rng.uniform(-1, 1, (100, 2))
    out = train(net, x, z, "widrow-hoff", 0.01)
    assert out is not net and out.name == "lin"
    for attr in ("weights", "bias", "mask", "motors"):
        np.testing.assert_array_equal(getattr(net, attr), getattr(before, attr))
    ref = WidrowHoff.from_network(net, eta=0.01).fit(x, z)
    np.testing.assert_array_equal(out.weights, ref.coef_)
    np.testing.assert_array_equal(out.bias, ref.intercept_)
    assert np.all(out.weights[~net.mask] == 0.0)
    assert not np.array_equal(out.weights, net.weights)
    np.testing.assert_array_equal(ref.to_network(net).weights, out.weights)
    assert ref.to_network(net).name == "lin-trained"
    assert huntgather.train is train


def test_train_rejects_bad_arguments():
    net = _linear_net()
    x, z = np.zeros((3, 4)), np.zeros((3, 2))
    with pytest.raises(ValueError, match="did you mean 'widrow-hoff'"):
        train(net, x, z, "widrow_hof", 0.01)
    with pytest.raises(ValueError, match="threshold units"):
        train(net, x, z, "perceptron", 0.5)
    for eta in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="eta"):
            train(net, x, z, "widrow-hoff", eta)
    with pytest.raises(ValueError, match="X has 5 features"):
        train(net, np.zeros((3, 5)), z, "widrow-hoff", 0.01)
    with pytest.raises(ValueError, match="Z must be"):
        train(net, x, np.zeros((3, 3)), "widrow-hoff", 0.01)


def test_train_a_threshold_preset_and_a_recurrent_one():
    net = huntgather.load_controller("paper-fig4b")
    with pytest.raises(ValueError, match="linear units"):
        train(net, np.zeros((1, 4)), np.zeros((1, 2)), "widrow-hoff", 0.01)
    x = np.array([[0.9, 0.1, 0.0, 0.0], [0.0, 0.0, 0.8, 0.2], [0.1, 0.2, 0.3, 0.4]])
    z = np.array([[1.0, 0.0], [0.0, 0.0], [1.0, 1.0]])
    out = train(net, x, z, "perceptron", 0.5)
    ref = Perceptron.from_network(net, eta=0.5).fit(x, z)
    np.testing.assert_array_equal(out.weights, ref.coef_)
    assert not np.array_equal(out.weights, net.weights)
    np.testing.assert_array_equal(net.weights, huntgather.PRESETS["paper-fig4b"].weights)
    literal = train(net, x, z, "perceptron-literal", 0.5)
    assert np.all(literal.weights >= net.weights)

    rec = huntgather.load_controller("recurrent-explorer")
    xr = np.hstack([x, np.zeros((3, 3))])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out_r = train(rec, xr, np.ones((3, 3)), "perceptron", 0.5)
    assert out_r.recurrent and np.all(out_r.weights[~rec.mask] == 0.0)
    with pytest.raises(ValueError, match="expecting 7 features"):
        train(rec, x, np.ones((3, 3)), "perceptron", 0.5)
