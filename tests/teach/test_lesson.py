"""Teaching by demonstration: the robot is driven by the teacher while the network learns."""

import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import huntgather as hg
from huntgather.teach.commands import FOUR_UNITS, TWO_UNITS, command_table
from huntgather.teach.lesson import teach, with_start
from huntgather.teach.recording import load_recording
from huntgather.teach.replay import replay
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.teachers import Demonstrator, Humanised, RouteFollower

ROBOT = hg.load_robot()
INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
SQUARE = [(2.8, 1.0), (2.8, 2.8), (1.0, 2.8), (1.0, 1.0)]


def blank(units: str) -> hg.Network:
    return hg.Network(units, INPUTS, np.zeros((2, 4)), [0.0, 0.0], name="taught")


def arena() -> hg.World:
    return hg.load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "obstacles": [{"shape": "disc", "x": 2.0, "y": 2.0, "radius": 0.3}],
            "targets": [{"x": 3.3, "y": 3.3}],
            "start": {"x": 1.0, "y": 1.0, "heading_deg": 0},
        }
    )


def test_the_robot_moves_by_the_teachers_command_not_the_networks():
    a = teach(
        arena(),
        ROBOT,
        blank("linear"),
        RouteFollower(SQUARE),
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
        4000,
    )
    b = teach(
        arena(),
        ROBOT,
        blank("linear"),
        RouteFollower(SQUARE),
        TeachingSettings(rule="widrow-hoff", eta=0.2, init="zero"),
        4000,
    )
    np.testing.assert_array_equal(a.path, b.path)  # same driving whatever is learned
    assert not np.array_equal(a.network.weights, b.network.weights)
    assert np.hypot(*(a.path[-1, :2] - np.array(SQUARE[-1]))) <= 0.15  # route completed
    assert len(a) < 4000  # the route ended before the sample budget


def test_each_sample_is_the_rule_applied_to_what_the_network_saw():
    s = teach(
        arena(),
        ROBOT,
        blank("linear"),
        RouteFollower(SQUARE),
        TeachingSettings(rule="widrow-hoff", eta=0.05, init="random"),
        500,
        seed=4,
    )
    trained = hg.train(s.initial, s.x, s.zeta, "widrow-hoff", 0.05)
    np.testing.assert_array_equal(trained.weights, s.network.weights)
    np.testing.assert_array_equal(s.network_at(len(s)).weights, s.network.weights)
    np.testing.assert_array_equal(s.network_at(0).weights, s.initial.weights)
    k = 123
    np.testing.assert_allclose(s.v[k], s.x[k] @ s.weights[k].T + s.bias[k], atol=1e-12)


def test_random_initial_weights_are_small_and_come_from_the_seed():
    a = teach(
        arena(),
        ROBOT,
        blank("linear"),
        RouteFollower(SQUARE),
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="random"),
        1,
        seed=9,
    )
    b = teach(
        arena(),
        ROBOT,
        blank("linear"),
        RouteFollower(SQUARE),
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="random"),
        1,
        seed=9,
    )
    assert np.all(np.abs(a.initial.weights) <= 0.05) and np.any(a.initial.weights != 0)
    np.testing.assert_array_equal(a.initial.weights, b.initial.weights)


@pytest.mark.parametrize(
    ("rule", "units", "eta"), [("widrow-hoff", "linear", 0.01), ("perceptron", "threshold", 0.5)]
)
def test_a_recording_replays_to_the_recorded_weights_exactly(tmp_path, rule, units, eta):
    path = tmp_path / "session.jsonl"
    world = hg.load_world("worlds/paper-arena.yaml")
    s = teach(
        world,
        ROBOT,
        blank(units),
        Demonstrator(ROBOT),
        TeachingSettings(rule=rule, eta=eta, init="zero"),
        1500,
        seed=2,
        record=path,
    )
    rec = load_recording(path)
    assert len(rec) == len(s) == 1500 and rec.complete
    assert rec.header["rule"] == rule and rec.header["eta"] == eta
    np.testing.assert_array_equal(rec.w[-1], s.network.weights)
    again = replay(rec)
    np.testing.assert_array_equal(again.weights, s.weights)
    np.testing.assert_array_equal(again.bias, s.bias)
    other = replay(rec, eta=eta * 2)
    assert not np.array_equal(other.network.weights, s.network.weights)


def test_replaying_several_passes_is_scikit_learns_sgd_over_the_samples_in_turn(tmp_path):
    from sklearn.linear_model import SGDRegressor

    path = tmp_path / "session.jsonl"
    world = hg.load_world("worlds/paper-arena.yaml")
    teach(
        world,
        ROBOT,
        blank("linear"),
        Demonstrator(ROBOT),
        TeachingSettings(rule="widrow-hoff", eta=0.02, init="zero"),
        300,
        record=path,
    )
    rec = load_recording(path)
    three = replay(rec, passes=3)
    assert len(three.errors) == 3 * len(rec) and len(three.weights) == 3 * len(rec) + 1
    np.testing.assert_array_equal(three.weights[: len(rec) + 1], replay(rec).weights)
    # SGDRegressor.partial_fit starts from zeros, as this session did.
    assert not np.any(rec.header["initial_weights"]) and not np.any(rec.header["initial_bias"])
    for unit in range(2):
        sgd = SGDRegressor(
            loss="squared_error", penalty=None, learning_rate="constant", eta0=0.02, shuffle=False
        )
        for _ in range(3):
            for x, z in zip(rec.x, rec.zeta[:, unit], strict=True):
                sgd.partial_fit(x[None], [z])
        np.testing.assert_allclose(three.network.weights[unit], sgd.coef_, rtol=0, atol=1e-12)
        np.testing.assert_allclose(three.network.bias[unit], sgd.intercept_[0], rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="passes must be a whole number >= 1"):
        replay(rec, passes=0)


def test_a_teaching_session_killed_midway_leaves_a_loadable_recording(tmp_path):
    path = tmp_path / "killed.jsonl"
    script = (  # noqa: UP031 - the script's own braces make str.format awkward
        "import numpy as np, huntgather as hg\n"
        "from huntgather.teach.lesson import teach\n"
        "from huntgather.teach.teachers import Demonstrator\n"
        "from huntgather.teach.settings import TeachingSettings\n"
        "r = hg.load_robot()\n"
        "w = hg.load_world({'arena': {'width': 4.0, 'height': 4.0}, 'random': {'obstacles': 4,"
        " 'targets': 2}})\n"
        "net = hg.Network('linear', %r, np.zeros((2, 4)), [0.0, 0.0])\n"
        "s = TeachingSettings(rule='widrow-hoff', eta=0.01, init='zero')\n"
        "teach(w, r, net, Demonstrator(r), s, 10**7, record=%r)\n"
    ) % (INPUTS, str(path))
    child = subprocess.Popen([sys.executable, "-c", script])
    try:
        deadline = time.time() + 60
        while time.time() < deadline:
            if path.exists() and path.read_bytes().count(b"\n") > 300:
                break
            time.sleep(0.05)
        else:
            pytest.fail("the child never wrote 300 samples")
    finally:
        os.kill(child.pid, signal.SIGKILL)
        child.wait()
    rec = load_recording(path)
    assert len(rec) >= 299
    again = replay(rec)
    np.testing.assert_array_equal(again.weights[1:], rec.w)


def test_the_demonstrator_avoids_everything_and_gathers_targets():
    world = hg.load_world("worlds/paper-arena.yaml")
    s = teach(
        world,
        ROBOT,
        blank("linear"),
        Demonstrator(ROBOT),
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
        6000,
    )
    kinds = [e.kind for e in s.events]
    assert "collision" not in kinds
    assert kinds.count("gather") >= 2


def test_a_left_biased_demonstrator_turns_left_more_often():
    world = hg.load_world("worlds/random.yaml")
    counts = {}
    for prefer in ("left", "right"):
        s = teach(
            world,
            ROBOT,
            blank("linear"),
            Demonstrator(ROBOT, prefer=prefer, bias=1.0),
            TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
            3000,
            seed=5,
        )
        counts[prefer] = s.commands.count("left") / max(1, s.commands.count("right"))
    assert counts["left"] > 2 * counts["right"]


def test_reaction_delay_shifts_the_commands_in_time():
    quick = teach(
        arena(),
        ROBOT,
        blank("linear"),
        RouteFollower(SQUARE),
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
        1000,
    )
    slow = teach(
        arena(),
        ROBOT,
        blank("linear"),
        Humanised(RouteFollower(SQUARE), delay=0.2),
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
        1000,
    )
    assert slow.commands[:20] == ["forward"] * 20
    assert quick.commands != slow.commands


def test_learning_rate_hz_sets_how_often_a_sample_is_taken():
    robot = hg.load_robot({"learning_rate_hz": 8})
    s = teach(
        arena(),
        robot,
        blank("linear"),
        RouteFollower(SQUARE),
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
        40,
    )
    assert len(s) == 40
    assert math.isclose(s.t[-1] - s.t[0], 39 / 8, abs_tol=0.011)


def test_retraining_starts_from_the_trained_weights():
    s = teach(
        arena(),
        ROBOT,
        blank("threshold"),
        RouteFollower(SQUARE),
        TeachingSettings(rule="perceptron", eta=0.5, init="zero"),
        800,
    )
    corner = with_start(arena(), (2.6, 1.0, 0.0))
    more = teach(
        corner,
        ROBOT,
        s.network,
        RouteFollower([(2.8, 2.0)]),
        TeachingSettings(rule="perceptron", eta=0.5, init="network"),
        300,
    )
    np.testing.assert_array_equal(more.initial.weights, s.network.weights)


def test_command_tables_for_one_and_two_units_per_motor():
    assert command_table(ROBOT, 2)["left"].tolist() == TWO_UNITS["left"]
    assert command_table(ROBOT, 4)["reverse"].tolist() == FOUR_UNITS["reverse"]
    fig7 = np.array([[1, -1, 0, 0], [0, 0, 1, -1]])
    for name, z in FOUR_UNITS.items():
        assert np.all(np.abs(fig7 @ np.array(z)) <= 1), name
    custom = hg.load_robot({"commands": {"forward": [1, 1, 0], "stop": [0, 0, 1]}})
    assert command_table(custom, 3)["stop"].tolist() == [0, 0, 1]
    with pytest.raises(ValueError, match="3 units"):
        command_table(ROBOT, 3)


@pytest.mark.parametrize(
    ("rule", "eta", "match"),
    [
        ("widrow-hof", 0.01, "unknown rule"),
        ("widrow-hoff", 0.0, "eta"),
        ("widrow-hoff", float("nan"), "eta"),
        ("perceptron", 0.5, "trains threshold units"),
    ],
)
def test_bad_teaching_arguments_are_refused(rule, eta, match):
    with pytest.raises(ValueError, match=match):
        teach(
            arena(),
            ROBOT,
            blank("linear"),
            RouteFollower(SQUARE),
            TeachingSettings(rule=rule, eta=eta, init="zero"),
            10,
        )


def test_a_demonstrator_steering_by_the_beams_turns_to_the_side_that_reads_more():
    world = hg.load_world(
        {
            "arena": {"width": 6.0, "height": 4.0},
            "walls": False,
            "targets": [{"x": 1.8, "y": 2.3}],
            "start": {"x": 1.0, "y": 2.0, "heading_deg": 0},
        }
    )
    s = teach(
        world,
        ROBOT,
        blank("linear"),
        Demonstrator(ROBOT, steer_by_beams=True),
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
        200,
    )
    left_only = (s.x[:, 2] > s.x[:, 3] + 0.05) & (s.x[:, 3] == 0)
    assert left_only.any()
    assert all(c == "left" for c in np.array(s.commands)[left_only])


def test_a_gentle_demonstrator_taps_stop_more_often_as_it_closes_in():
    world = hg.load_world(
        {
            "arena": {"width": 6.0, "height": 4.0},
            "walls": False,
            "targets": [{"x": 3.3, "y": 2.0}],
            "start": {"x": 1.0, "y": 2.0, "heading_deg": 0},
        }
    )
    gentle = Demonstrator(ROBOT, slow_gap=1.0)
    s = teach(
        world,
        ROBOT,
        blank("linear"),
        gentle,
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
        1500,
        seed=3,
    )
    cmds = np.array(s.commands)
    seen = s.x[:, 2] > 0
    far, near = seen & (s.x[:, 2] < 0.4), seen & (s.x[:, 2] > 0.6)
    assert far.sum() > 10 and near.sum() > 10
    assert np.mean(cmds[near] == "stop") > np.mean(cmds[far] == "stop") + 0.2
    assert [e.kind for e in s.events].count("gather") == 1


def test_a_veering_demonstrator_turns_away_before_it_is_near():
    world = hg.load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "start": {"x": 2.9, "y": 2.0, "heading_deg": 0},
        }
    )
    plain = teach(
        world,
        ROBOT,
        blank("linear"),
        Demonstrator(ROBOT),
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
        40,
    )
    veer = Demonstrator(ROBOT, veer_gap=1.0)
    early = teach(
        world,
        ROBOT,
        blank("linear"),
        veer,
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
        40,
        seed=1,
    )
    assert set(plain.commands) == {"forward"}  # the wall 0.9 m ahead is not yet near
    assert {"left", "right"} & set(early.commands)


def test_a_demonstrator_backs_off_from_what_is_too_close_ahead():
    world = hg.load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "start": {"x": 3.55, "y": 2.0, "heading_deg": 0},
        }
    )
    careful = Demonstrator(ROBOT, back_gap=0.4)
    s = teach(
        world,
        ROBOT,
        blank("linear"),
        careful,
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
        30,
    )
    assert s.commands[0] == "reverse"  # the wall is 0.27 m ahead of the front
    assert s.path[-1, 0] < s.path[0, 0]  # it backed away
    plain = teach(
        world,
        ROBOT,
        blank("linear"),
        Demonstrator(ROBOT),
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
        30,
    )
    assert "reverse" not in plain.commands
