"""Graded wheel targets, rounds and undo in a lesson, and what the recording keeps of them."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import huntgather as hg
from huntgather.teach.commands import targets_from_wheels
from huntgather.teach.lesson import Lesson
from huntgather.teach.recording import RecordingError, load_recording
from huntgather.teach.replay import replay
from huntgather.teach.settings import TeachingSettings

ROBOT = hg.load_robot()
INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
CORGI_MOTORS = np.array([[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0]])
wheel = st.floats(-1.0, 1.0, allow_nan=False)


def world() -> hg.World:
    return hg.load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "obstacles": [{"shape": "disc", "x": 2.0, "y": 3.0, "radius": 0.3}],
            "targets": [{"x": 3.0, "y": 1.2}, {"x": 1.0, "y": 3.0}],
            "start": {"x": 1.0, "y": 1.0, "heading_deg": 20},
        }
    )


def wh(**changes) -> TeachingSettings:
    return TeachingSettings(rule="widrow-hoff", eta=0.05, init="zero", **changes)


def blank(units: str = "linear") -> hg.Network:
    return hg.Network(units, INPUTS, np.zeros((2, 4)), [0.0, 0.0], name="taught")


def drive(lesson: Lesson, steps: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        lesson.step(rng.uniform(0.0, 1.0, 2))


@given(wheel, wheel)
def test_linear_units_learn_the_wheel_targets_themselves(left, right):
    np.testing.assert_array_equal(
        targets_from_wheels(np.eye(2), False, [left, right]), [left, right]
    )


@given(wheel, wheel)
def test_threshold_units_are_on_from_half_speed(left, right):
    z = targets_from_wheels(np.eye(2), True, [left, right])
    np.testing.assert_array_equal(z, [left >= 0.5, right >= 0.5])
    # Two units per motor (paper Fig 7): forward from half speed ahead, reverse from half back.
    z4 = targets_from_wheels(CORGI_MOTORS, True, [left, right])
    np.testing.assert_array_equal(z4, [left >= 0.5, -left >= 0.5, right >= 0.5, -right >= 0.5])


@given(wheel, wheel)
def test_linear_units_through_any_motor_matrix_drive_the_wheels_asked_for(left, right):
    z = targets_from_wheels(CORGI_MOTORS, False, [left, right])
    np.testing.assert_allclose(CORGI_MOTORS @ z, [left, right], atol=1e-12)


def test_wheel_targets_of_the_wrong_width_are_refused():
    with pytest.raises(ValueError, match="2 numbers, one per motor"):
        targets_from_wheels(np.eye(2), False, [0.5, 0.5, 0.5])


def test_a_graded_step_drives_by_the_targets_and_records_them(tmp_path):
    path = tmp_path / "graded.jsonl"
    lesson = Lesson(world(), ROBOT, blank(), wh(), seed=1, record=path)
    start = lesson.sim.pose[0].copy()
    for _ in range(50):
        lesson.step(np.array([0.5, 0.5]))
    lesson.close()
    moved = lesson.sim.pose[0][:2] - start[:2]
    # Half speed on both wheels for 0.5 s: 0.075 m straight ahead.
    assert np.hypot(*moved) == pytest.approx(0.5 * ROBOT.config.max_wheel_speed * 0.5, rel=1e-9)
    rec = load_recording(path)
    assert rec.command == ["graded"] * 50
    np.testing.assert_array_equal(rec.wheels, np.full((50, 2), 0.5))
    np.testing.assert_array_equal(rec.zeta, np.full((50, 2), 0.5))


def test_rounds_are_counted_and_recorded(tmp_path):
    path = tmp_path / "rounds.jsonl"
    lesson = Lesson(world(), ROBOT, blank(), wh(), seed=2, record=path)
    drive(lesson, 10, 0)
    lesson.new_round()
    drive(lesson, 10, 1)
    lesson.new_round()
    lesson.step("forward")
    lesson.close()
    rec = load_recording(path)
    assert rec.round == [0] * 10 + [1] * 10 + [2]
    assert rec.wheels is not None and np.isnan(rec.wheels[-1]).all()  # a plain command


def test_undo_puts_back_the_weights_from_before_the_withdrawn_samples(tmp_path):
    path = tmp_path / "undo.jsonl"
    lesson = Lesson(world(), ROBOT, blank(), wh(), seed=3, record=path)
    drive(lesson, 200, 0)
    kept = lesson.network
    drive(lesson, 100, 1)
    assert lesson.undo(1.0) == 100  # the last second: 100 samples of 10 ms
    assert len(lesson) == 200
    np.testing.assert_array_equal(lesson.network.weights, kept.weights)
    np.testing.assert_array_equal(lesson.network.bias, kept.bias)
    drive(lesson, 50, 2)
    lesson.close()
    rec = load_recording(path)
    assert len(rec) == 250 and rec.undone == 100
    # Learning again over what the recording kept gives the lesson's weights, bit for bit.
    again = replay(rec)
    np.testing.assert_array_equal(again.network.weights, lesson.network.weights)
    np.testing.assert_array_equal(again.network.bias, lesson.network.bias)
    # Nothing recorded is lost: the withdrawn samples stay in the file.
    lines = path.read_text().splitlines()
    assert len(lines) == 1 + 300 + 1 + 50 and json.loads(lines[301]) == {
        "undo": 200,
        "t": pytest.approx(lesson.log["t"][199] + 1.01, abs=0.02),
    }


def test_undo_of_nothing_and_of_everything():
    lesson = Lesson(world(), ROBOT, blank(), wh(), seed=4)
    assert lesson.undo(5.0) == 0
    drive(lesson, 30, 0)
    assert lesson.undo(60.0) == 30 and len(lesson) == 0
    np.testing.assert_array_equal(lesson.network.weights, lesson.initial.weights)
    with pytest.raises(ValueError, match="finite number >= 0"):
        lesson.undo(float("nan"))


@pytest.mark.parametrize("bad, reason", [(5, "from 0 to 3"), (-1, "from 0 to 3"), ("x", "from 0")])
def test_a_bad_undo_line_names_the_line(tmp_path, bad, reason):
    path = tmp_path / "bad.jsonl"
    lesson = Lesson(world(), ROBOT, blank(), wh(), seed=5, record=path)
    drive(lesson, 3, 0)
    lesson.close()
    with path.open("a") as f:
        f.write(json.dumps({"undo": bad, "t": 1.0}) + "\n")
    with pytest.raises(RecordingError, match=f"line 5: 'undo' must be a sample index {reason}"):
        load_recording(path)


def test_threshold_units_learn_graded_input_as_on_or_off(tmp_path):
    lesson = Lesson(
        world(), ROBOT, blank("threshold"), TeachingSettings(rule="perceptron", eta=0.5), seed=6
    )
    lesson.step(np.array([0.7, 0.2]))
    np.testing.assert_array_equal(lesson.log["zeta"][-1], [1.0, 0.0])
    np.testing.assert_array_equal(lesson.outputs, [1.0, 0.0])  # driven as the units would


def test_a_reaction_delay_pairs_each_target_with_what_was_seen_before_it():
    plain = Lesson(world(), ROBOT, blank(), wh(), seed=7)
    late = Lesson(world(), ROBOT, blank(), wh(delay=0.2), seed=7)
    seen = []
    for k in range(60):
        wheels = np.array([0.6, 0.4 + 0.005 * k])
        seen.append(plain.sim.sense()[0, plain.index].copy())
        plain.step(wheels)
        late.step(wheels)
    # The same drive: the same path; learning starts once 20 steps have been seen.
    np.testing.assert_array_equal(np.array(plain.path), np.array(late.path))
    assert len(plain) == 60 and len(late) == 40
    np.testing.assert_array_equal(np.array(late.log["x"]), np.array(seen[:40]))
    np.testing.assert_array_equal(np.array(late.log["zeta"]), np.array(plain.log["zeta"][20:]))
    late.new_round()  # what was seen before the robot moved does not count
    late.step(np.array([0.5, 0.5]))
    assert len(late) == 40
    with pytest.raises(ValueError, match="delay"):
        Lesson(world(), ROBOT, blank(), wh(delay=-0.1))
