"""Replaying several recordings one after another: scikit-learn's SGD over all their samples
in turn, from the first's initial weights; recordings that differ are refused in one line."""

from __future__ import annotations

import numpy as np
import pytest

import huntgather as hg
from huntgather.teach.lesson import teach
from huntgather.teach.recording import load_recording
from huntgather.teach.replay import check_alike, replay
from huntgather.teach.scripted import blank_network
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.teachers import Demonstrator

ROBOT = hg.load_robot()
ETA = 0.02


def _record(path, seed: int, rule: str = "widrow-hoff", samples: int = 200):
    units = "threshold" if rule.startswith("perceptron") else "linear"
    teach(
        hg.load_world("drive-room"),
        ROBOT,
        blank_network(units),
        Demonstrator(ROBOT),
        TeachingSettings(rule=rule, eta=ETA, init="zero"),
        samples,
        seed=seed,
        record=path,
    )
    return load_recording(path)


@pytest.fixture(scope="module")
def two(tmp_path_factory):
    where = tmp_path_factory.mktemp("several")
    return _record(where / "a.jsonl", 1), _record(where / "b.jsonl", 2, samples=150)


def test_two_recordings_are_scikit_learns_sgd_over_both_in_turn(two) -> None:
    from sklearn.linear_model import SGDRegressor

    a, b = two
    both = replay([a, b], passes=2)
    n = len(a) + len(b)
    assert len(both.errors) == 2 * n and len(both.weights) == 2 * n + 1
    # The first recording alone is where the sequence starts, bit for bit.
    np.testing.assert_array_equal(both.weights[: len(a) + 1], replay(a).weights)
    for unit in range(2):
        sgd = SGDRegressor(
            loss="squared_error", penalty=None, learning_rate="constant", eta0=ETA, shuffle=False
        )
        for _ in range(2):
            for rec in (a, b):
                for x, z in zip(rec.x, rec.zeta[:, unit], strict=True):
                    sgd.partial_fit(x[None], [z])
        np.testing.assert_allclose(both.network.weights[unit], sgd.coef_, rtol=0, atol=1e-12)
        np.testing.assert_allclose(both.network.bias[unit], sgd.intercept_[0], rtol=0, atol=1e-12)


def test_one_recording_in_a_list_is_the_recording_alone(two) -> None:
    a, _ = two
    np.testing.assert_array_equal(replay([a]).weights, replay(a).weights)
    np.testing.assert_array_equal(replay(a).weights[-1], a.w[-1])


def test_recordings_of_another_rule_or_inputs_are_refused_in_one_line(two, tmp_path) -> None:
    a, _ = two
    other = _record(tmp_path / "p.jsonl", 3, rule="perceptron", samples=20)
    with pytest.raises(ValueError, match=r"^p\.jsonl: rule 'perceptron' differs from a\.jsonl's"):
        check_alike([a, other], ["a.jsonl", "p.jsonl"])
    with pytest.raises(ValueError, match="recording 2: rule"):
        replay([a, other])
    fewer = load_recording(tmp_path / "p.jsonl")
    fewer.header = {**a.header, "inputs": a.header["inputs"][:3]}
    with pytest.raises(ValueError, match="recording 2: inputs"):
        replay([a, fewer])
    with pytest.raises(ValueError, match="no recordings"):
        replay([])
