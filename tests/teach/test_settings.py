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
