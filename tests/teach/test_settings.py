"""Teaching settings: the paper's defaults, one check, learn_hz, and replay of the options."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

import huntgather as hg
from huntgather.teach.lesson import teach
from huntgather.teach.recording import load_recording
from huntgather.teach.replay import replay
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.teachers import RouteFollower

INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
ROUTE = [(2.4, 0.6), (2.4, 2.4), (0.6, 2.4), (0.6, 0.6)]
WORLD = {"arena": {"width": 3.0, "height": 3.0}, "random": {"obstacles": 2, "targets": 2}}


def test_for_rule_fills_the_paper_defaults():
    wh = TeachingSettings.for_rule("widrow-hoff")
    assert (wh.eta, wh.init, wh.average, wh.learn_hz) == (0.01, "random", False, None)
    pe = TeachingSettings.for_rule("perceptron", pocket=True)
    assert (pe.eta, pe.init, pe.pocket) == (0.5, "zero", True)
    assert TeachingSettings(rule="perceptron", eta=0.5).init == "network"
    with pytest.raises(ValidationError):
        wh.eta = 0.2  # frozen


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"eta": float("nan")}, "eta: expected a finite number > 0 and <= 1000, got nan"),
        ({"eta": "0.1"}, "valid number"),
        ({"averge": True}, "Extra inputs are not permitted"),
        ({"learn_hz": 0.0}, "greater than 0"),
        ({"learn_hz": float("inf")}, "finite number"),
        ({"pocket": True}, "pocket is a Perceptron option"),
        ({"average": 0}, "average must be"),
    ],
)
def test_bad_settings_are_refused_with_the_one_message(changes, message):
    with pytest.raises(ValueError, match=message):
        TeachingSettings.for_rule("widrow-hoff", **changes)


def _lesson(settings: TeachingSettings, samples: int, record=None):
    robot = hg.load_robot()
    net = hg.Network("linear", INPUTS, np.zeros((2, 4)), np.zeros(2))
    route = RouteFollower(ROUTE, loops=5)
    world = hg.load_world(WORLD)
    return teach(world, robot, net, route, settings, samples, seed=3, record=record)


def test_learn_hz_takes_a_sample_every_so_many_steps():
    every = _lesson(TeachingSettings.for_rule("widrow-hoff", eta=0.05), 40)
    at_25 = _lesson(TeachingSettings.for_rule("widrow-hoff", eta=0.05, learn_hz=25.0), 40)
    np.testing.assert_allclose(np.diff(every.t), 0.01)
    np.testing.assert_allclose(np.diff(at_25.t), 0.04)


@pytest.mark.parametrize(
    "changes",
    [
        {"average": True},
        {"average": 30},
        {"learning_rate": "invscaling", "power_t": 0.5},
        {"learning_rate": "normalised", "eta": 0.2},
    ],
)
def test_replay_reproduces_a_session_with_options_bit_for_bit(tmp_path, changes):
    settings = TeachingSettings.for_rule("widrow-hoff", **{"eta": 0.05, **changes})
    session = _lesson(settings, 200, record=tmp_path / "r.jsonl")
    rec = load_recording(tmp_path / "r.jsonl")
    assert rec.header["notes"]["learning"]["average"] == settings.average
    again = replay(rec)
    np.testing.assert_array_equal(again.network.weights, session.network.weights)
    np.testing.assert_array_equal(again.network.bias, session.network.bias)
    np.testing.assert_array_equal(again.weights, session.weights)
    plain = _lesson(TeachingSettings.for_rule("widrow-hoff", eta=0.05), 200)
    assert not np.array_equal(plain.network.weights, session.network.weights)


def test_obstacle_weight_is_a_least_squares_option_in_its_range():
    ls = TeachingSettings(rule="least-squares", eta=1.0, obstacle_weight=30.0)
    assert ls.learning["obstacle_weight"] == 30.0
    assert "obstacle_weight" not in TeachingSettings(rule="least-squares", eta=1.0).learning
    with pytest.raises(ValueError, match="obstacle_weight is a least-squares option"):
        TeachingSettings.for_rule("widrow-hoff", obstacle_weight=5.0)
    for bad in (-1.0, 1001.0, float("nan")):
        with pytest.raises(ValueError, match="obstacle_weight"):
            TeachingSettings(rule="least-squares", eta=1.0, obstacle_weight=bad)


def test_a_sample_counts_more_the_closer_an_obstacle_and_replay_keeps_it(tmp_path):
    settings = TeachingSettings(rule="least-squares", eta=1.0, init="zero", obstacle_weight=30.0)
    session = _lesson(settings, 400, record=tmp_path / "r.jsonl")
    # the lesson's weights are the weighted least-squares fit of its samples (delta 100 prior)
    a = np.hstack([session.x, np.ones((len(session.x), 1))])
    s = 1.0 + 30.0 * session.x[:, :2].max(axis=1)
    lhs = (a * s[:, None]).T @ a + np.eye(5) / 100.0
    sol = np.linalg.solve(lhs, (a * s[:, None]).T @ session.zeta)
    np.testing.assert_allclose(session.network.weights, sol[:-1].T, atol=1e-8)
    np.testing.assert_allclose(session.network.bias, sol[-1], atol=1e-8)
    again = replay(load_recording(tmp_path / "r.jsonl"))
    np.testing.assert_array_equal(again.network.weights, session.network.weights)
    np.testing.assert_array_equal(again.network.bias, session.network.bias)
    plain = _lesson(TeachingSettings(rule="least-squares", eta=1.0, init="zero"), 400)
    assert not np.allclose(plain.network.weights, session.network.weights, atol=1e-3)


def test_undo_with_the_obstacle_weight_puts_the_weights_back_exactly():
    settings = TeachingSettings(rule="least-squares", eta=1.0, init="zero", obstacle_weight=30.0)
    learning = _learning(settings)
    rng = np.random.default_rng(5)
    x, z = rng.uniform(0, 1, (120, 4)), rng.uniform(-1, 1, (120, 2))
    for k in range(120):
        learning.learn(0.01 * k, np.zeros(3), x[k], "graded", z[k])
    at_80 = (learning.weights[80].copy(), learning.bias[80].copy())
    assert learning.undo(80, 1.2) == 40
    np.testing.assert_array_equal(learning.learner.coef_, at_80[0])
    np.testing.assert_array_equal(learning.learner.intercept_, at_80[1])
    # and the weighting mattered: the unweighted fit of the same 80 samples is another
    plain = _learning(TeachingSettings(rule="least-squares", eta=1.0, init="zero"))
    for k in range(80):
        plain.learn(0.01 * k, np.zeros(3), x[k], "graded", z[k])
    assert not np.allclose(plain.learner.coef_, at_80[0], atol=1e-3)


def _learning(settings: TeachingSettings):
    from huntgather.teach.online import Learning

    net = hg.Network("linear", INPUTS, np.zeros((2, 4)), np.zeros(2))
    return Learning(hg.load_robot(), net, settings, np.random.default_rng(0))
