"""Teaching through the bridge: the same online learning on any RobotIO."""

from collections import deque

import numpy as np

import huntgather as hg
from huntgather.bridge import SimulatedIO, drive_loop, teach_loop
from huntgather.bridge.teaching_loop import teach_tick
from huntgather.teach.commands import targets_from_wheels
from huntgather.teach.online import Learning
from huntgather.teach.recording import load_recording
from huntgather.teach.replay import replay
from huntgather.teach.settings import TeachingSettings

INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
WORLD = {
    "arena": {"width": 4.0, "height": 4.0},
    "obstacles": [{"shape": "disc", "x": 2.2, "y": 2.0, "radius": 0.3}],
    "start": {"x": 1.0, "y": 2.0, "heading_deg": 0},
}


def avoid(x: np.ndarray, t: float) -> str:
    """A scripted joystick: turn left when an obstacle reads, else forward."""
    return "left" if max(x[0], x[1]) > 0.3 else "forward"


def test_teaching_over_robot_io_learns_records_and_replays(tmp_path):
    robot = hg.load_robot()
    io = SimulatedIO(hg.load_world(WORLD), robot, seed=0)
    net = hg.Network("linear", INPUTS, np.zeros((2, 4)), [0.0, 0.0], name="bridge")
    path = tmp_path / "robot.jsonl"
    learning, counts = teach_loop(
        io, robot, net, "widrow-hoff", 0.05, avoid, 10.0, rate_hz=8.0, record=path
    )
    assert counts["samples"] == len(learning) > 70
    assert "left" in learning.log["cmd"] and "forward" in learning.log["cmd"]
    assert not np.array_equal(learning.network.weights, net.weights)
    assert not np.allclose(io.pose, [1.0, 2.0, 0.0], atol=0.3)  # it was driven
    rec = load_recording(path)
    assert len(rec) == len(learning) and rec.header["notes"]["driver"] == "bridge"
    np.testing.assert_array_equal(replay(rec).network.weights, learning.network.weights)


def test_with_no_command_the_network_drives_as_the_controller_loop_would():
    robot = hg.load_robot()
    net = hg.load_controller("paper-fig2")
    taught = SimulatedIO(hg.load_world(WORLD), robot, seed=0)
    learning, counts = teach_loop(
        taught, robot, net, "widrow-hoff", 0.01, lambda x, t: None, 5.0, rate_hz=8.0
    )
    driven = SimulatedIO(hg.load_world(WORLD), robot, seed=0)
    drive_loop(driven, net, 5.0, rate_hz=8.0)
    assert counts["samples"] == 0 and counts["watched"] > 0
    np.testing.assert_array_equal(learning.network.weights, net.weights)
    np.testing.assert_allclose(taught.pose, driven.pose, atol=1e-12)


def test_the_fig7_network_is_taught_on_the_corgi_profile():
    robot = hg.load_robot("robots/corgi.yaml")
    net = hg.load_controller("corgi-fig7")
    io = SimulatedIO(hg.load_world(WORLD), robot, seed=1)
    learning, counts = teach_loop(io, robot, net, "perceptron", 0.5, avoid, 8.0, rate_hz=8.0)
    assert counts["samples"] > 40
    assert learning.network.weights.shape == (4, len(net.inputs))
    assert np.any(learning.network.weights != 0)


def steer(x: np.ndarray, t: float) -> np.ndarray:
    """A scripted stick: graded wheels, slower on the side away from an obstacle."""
    near = max(x[0], x[1])
    return np.array([0.8 - near, 0.8 + near])


def test_graded_wheel_targets_teach_through_the_same_tick(tmp_path):
    robot = hg.load_robot()
    io = SimulatedIO(hg.load_world(WORLD), robot, seed=0)
    net = hg.Network("linear", INPUTS, np.zeros((2, 4)), [0.0, 0.0], name="graded")
    path = tmp_path / "graded.jsonl"
    learning, counts = teach_loop(io, robot, net, "least-squares", 1.0, steer, 6.0, record=path)
    assert counts["samples"] == len(learning) > 40
    rec = load_recording(path)
    assert set(rec.command) == {"graded"} and rec.wheels is not None
    expected = [targets_from_wheels(net.motors, False, steer(x, 0.0)) for x in rec.x]
    np.testing.assert_allclose(rec.zeta, expected)  # one linear unit per wheel: the wheels
    np.testing.assert_allclose(rec.wheels, rec.zeta)
    assert len(np.unique(rec.zeta[:, 0])) > 2  # graded, not three commands
    np.testing.assert_array_equal(replay(rec).network.weights, learning.network.weights)


def test_teach_tick_with_seen_inputs_learns_what_was_seen_k_ticks_before():
    robot = hg.load_robot()
    io = SimulatedIO(hg.load_world(WORLD), robot, seed=0)
    net = hg.Network("linear", INPUTS, np.zeros((2, 4)), [0.0, 0.0])
    learning = Learning(
        robot, net, TeachingSettings(rule="least-squares", eta=1.0), np.random.default_rng(0)
    )
    seen: deque[np.ndarray] = deque(maxlen=3)  # k = 2 ticks
    shown, previous = [], np.zeros(2)
    for tick in range(6):
        x = np.full(4, float(tick))
        shown.append(x)
        previous = teach_tick(io, learning, x, previous, np.array([0.5, 0.5]), tick / 8, None, seen)
        assert len(learning) == max(0, tick - 1)
    np.testing.assert_array_equal(learning.log["x"], shown[:4])
    np.testing.assert_allclose(learning.log["t"], [2 / 8, 3 / 8, 4 / 8, 5 / 8])
    np.testing.assert_array_equal(io.motors, [[0.5, 0.5]])  # it drove from the first tick
