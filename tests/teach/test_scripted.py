"""The scripted lesson behind `huntgather teach`: its defaults, its route, and what it writes."""

from __future__ import annotations

import json

import numpy as np
import pytest

import huntgather as hg
from huntgather.teach.lesson import teach
from huntgather.teach.rules import RULE_DEFAULTS
from huntgather.teach.scripted import (
    ROUTE_INSET,
    blank_network,
    default_route,
    scripted_lesson,
)
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.tapping import LESSON_ETA, LESSON_HZ, LESSON_ROUNDS
from huntgather.teach.teachers import RouteFollower

WORLD = {
    "name": "small",
    "arena": {"width": 3.0, "height": 2.0},
    "targets": [{"x": 2.3, "y": 0.7}],
    "start": {"x": 2.5, "y": 1.5, "heading_deg": 0},
}


def test_default_route_starts_at_the_corner_nearest_the_start_and_runs_anticlockwise() -> None:
    d = ROUTE_INSET
    # By hand: the corners d inside a 3 m x 2 m arena; (3 - d, 2 - d) is nearest (2.5, 1.5).
    assert default_route(hg.load_world(WORLD)) == [(3 - d, 2 - d), (d, 2 - d), (d, d), (3 - d, d)]


def test_default_route_refuses_an_arena_too_small_for_it() -> None:
    tiny = {**WORLD, "arena": {"width": 1.0, "height": 1.0}, "targets": [], "start": {}}
    with pytest.raises(ValueError, match="too small for the default route"):
        default_route(hg.load_world(tiny))


def test_blank_network_is_zero_on_the_default_inputs() -> None:
    net = blank_network("threshold")
    assert net.units == "threshold"
    assert net.inputs == ["obstacle_left", "obstacle_right", "target_left", "target_right"]
    assert not net.weights.any() and not net.bias.any()


def test_a_route_outside_the_arena_is_refused_before_anything_runs(tmp_path) -> None:
    with pytest.raises(ValueError, match=r"--route: waypoint \(5, 1\) lies outside the arena"):
        scripted_lesson(
            WORLD, tmp_path / "r.jsonl", tmp_path, teacher="route", route=[(1.0, 1.0), (5.0, 1.0)]
        )
    assert not (tmp_path / "r.jsonl").exists()


def test_the_lesson_is_teach_itself_and_session_json_says_what_it_did(tmp_path) -> None:
    route = [(0.8, 0.8), (2.2, 0.8), (2.2, 1.4)]
    lesson = scripted_lesson(
        WORLD, tmp_path / "r.jsonl", tmp_path, teacher="route", rule="perceptron",
        samples=60, route=route, seed=3, try_seconds=2.0,
    )  # fmt: skip
    # The same lesson by hand: the paper's defaults for the rule, the blank network, teach().
    init, eta = RULE_DEFAULTS["perceptron"]["init"], RULE_DEFAULTS["perceptron"]["eta"]
    world, robot = hg.load_world(WORLD), hg.load_robot()
    alone = teach(
        world, robot, blank_network("threshold"), RouteFollower(route, loops=1_000_000),
        TeachingSettings(rule="perceptron", eta=eta, init=init), 60, seed=3,
    )  # fmt: skip
    assert np.array_equal(lesson.session.network.weights, alone.network.weights)
    assert np.array_equal(lesson.session.network.bias, alone.network.bias)
    summary = json.loads((tmp_path / "session.json").read_text())
    assert summary == lesson.summary
    assert (summary["rule"], summary["eta"], summary["init"]) == ("perceptron", eta, init)
    assert summary["taught"]["samples"] == len(alone) == 60
    assert summary["weights"] == alone.network.weights.tolist()
    assert summary["route"] == [list(p) for p in route]
    assert set(summary["files"]) == {"controller", "figure", "recording"}
    assert hg.load_controller(lesson.files["controller"]).name == "taught-perceptron"


def test_tapping_brings_its_own_lesson(tmp_path) -> None:
    lesson = scripted_lesson(
        WORLD, tmp_path / "r.jsonl", tmp_path, teacher="tapping", samples=5, try_seconds=0.5
    )
    s = lesson.summary
    assert (s["eta"], s["rounds"], s["learning_rate_hz"]) == (LESSON_ETA, LESSON_ROUNDS, LESSON_HZ)
    told = scripted_lesson(
        WORLD, tmp_path / "s.jsonl", tmp_path / "s", teacher="tapping", eta=0.2, rounds=4.0,
        learn_hz=10.0, samples=5, try_seconds=0.5,
    )  # fmt: skip
    s = told.summary
    assert (s["eta"], s["rounds"], s["learning_rate_hz"]) == (0.2, 4.0, 10.0)
