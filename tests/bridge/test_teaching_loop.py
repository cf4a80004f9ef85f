"""Teaching through the bridge: the same online learning on any RobotIO."""

import numpy as np

import huntgather as hg
from huntgather.bridge import SimulatedIO, drive_loop, teach_loop
from huntgather.teach.recording import load_recording
from huntgather.teach.replay import replay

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
