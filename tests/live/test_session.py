"""LiveSession: what the live window shows and changes, driven without a display."""

import itertools
import re

import numpy as np
import pytest

import huntgather as hg
from huntgather.config import ConfigError
from huntgather.live.mode_switch import default_recording_path
from huntgather.live.session import LiveSession
from huntgather.sim.presets import FIG2_WEIGHTS
from huntgather.teach.recording import load_recording

ROBOT = hg.load_robot()
INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]


def arena() -> hg.World:
    return hg.load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "obstacles": [{"shape": "disc", "x": 2.0, "y": 3.0, "radius": 0.3}],
            "targets": [{"x": 3.3, "y": 1.6}],
            "start": {"x": 1.0, "y": 1.0, "heading_deg": 0},
        }
    )


def blank() -> hg.Network:
    return hg.Network("linear", INPUTS, np.zeros((2, 4)), [0.0, 0.0], name="taught")


def params(net: hg.Network) -> np.ndarray:
    return np.concatenate([net.weights.ravel(), net.bias])


def teacher(**kw) -> LiveSession:
    return LiveSession(arena(), ROBOT, kw.pop("network", blank()), "widrow-hoff", 0.05, **kw)


def watcher(**kw) -> LiveSession:
    net = hg.load_controller("paper-fig2")
    return LiveSession(arena(), ROBOT, net, "widrow-hoff", 0.05, mode="watch", **kw)


def test_teaching_forward_moves_the_robot_forward_and_learns():
    s = teacher()
    before = params(s.network)
    assert s.mode == "teach" and s.samples == 0 and s.path.shape == (1, 3)
    for _ in range(100):
        assert s.step("forward") is True
    assert s.samples == 100 and s.command == "forward"
    np.testing.assert_array_equal(s.targets, [1.0, 1.0])
    np.testing.assert_array_equal(s.outputs, [1.0, 1.0])
    x, y, heading = s.sim.pose[0]
    assert x > 1.05 and abs(y - 1.0) < 1e-6 and abs(heading) < 1e-6  # heading 0: along +x
    assert not np.array_equal(params(s.network), before)
    assert s.path.shape == (101, 3) and np.allclose(s.path[-1], s.sim.pose[0])
    assert len(s.errors) == 100 and all(e >= 0 for e in s.errors)
    assert s.errors[0] == pytest.approx(2.0)  # |1 - 0| + |1 - 0| on zero weights
    assert s.readings.shape == (ROBOT.n_sensors,) and s.time == pytest.approx(1.0)
    assert s.gathered == 0 and s.collisions == 0 and s.recording is None
    s.close()


def test_in_teach_mode_no_key_teaches_nothing_and_the_robot_stands():
    s = teacher()
    before = params(s.network)
    for _ in range(50):
        assert s.step(None) is False
    assert s.samples == 0 and s.command is None and s.targets is None
    np.testing.assert_array_equal(s.sim.pose[0], [1.0, 1.0, 0.0])
    np.testing.assert_array_equal(params(s.network), before)
    assert s.time == pytest.approx(0.5) and len(s.path) == 51 and len(s.errors) == 0
    # and after driving, letting go holds the robot still again without learning
    for _ in range(30):
        s.step("forward")
    for _ in range(100):
        s.step(None)
    pose = s.sim.pose[0].copy()
    for _ in range(10):
        s.step(None)
    np.testing.assert_allclose(s.sim.pose[0], pose, atol=1e-9)
    assert s.samples == 30


def test_in_watch_mode_the_network_drives_and_nothing_is_learned():
    s = watcher()
    before = params(s.network)
    for _ in range(150):
        assert s.step(None) is False
        assert s.step("left") is False  # a key without take-over is not a correction
    assert s.samples == 0 and s.command is None and s.targets is None
    np.testing.assert_array_equal(params(s.network), before)
    np.testing.assert_array_equal(s.network.weights, FIG2_WEIGHTS)
    assert np.hypot(*(s.sim.pose[0, :2] - [1.0, 1.0])) > 0.1  # it drove itself


def test_take_over_learns_only_while_held():
    s = watcher()
    history = [params(s.network)]
    plan = [(None, False)] * 40 + [("left", True)] * 30 + [(None, True)] * 10 + [(None, False)] * 40
    for command, held in plan:
        learned = s.step(command, takeover=held)
        assert learned == (command is not None and held)
        assert s.takeover == held
        history.append(params(s.network))
    changed = [not np.array_equal(a, b) for a, b in itertools.pairwise(history)]
    assert changed == [c is not None and h for c, h in plan]
    assert s.samples == 30


def test_take_over_samples_are_tagged_in_the_recording(tmp_path):
    s = watcher(record=tmp_path / "r.jsonl")
    for _ in range(20):
        s.step(None)
    for _ in range(15):
        s.step("right", takeover=True)
    s.close()
    rec = load_recording(tmp_path / "r.jsonl")
    assert len(rec) == 15 and set(rec.tag) == {"takeover"} and set(rec.command) == {"right"}


def test_pause_stops_time():
    s = teacher()
    s.advance(0.1, "forward")
    time, pose, n = s.time, s.sim.pose.copy(), s.samples
    assert s.toggle_pause() is True and s.paused
    assert s.advance(1.0, "forward") == 0
    assert s.step("forward") is False
    assert s.time == time and s.samples == n
    np.testing.assert_array_equal(s.sim.pose, pose)
    assert s.toggle_pause() is False
    assert s.advance(0.05, "forward") == 5 and s.time == pytest.approx(time + 0.05)


def test_speed_scales_the_steps_run_for_the_same_real_time():
    counts = {}
    for speed in (0.25, 1, 4):
        s = teacher()
        s.set_speed(speed)
        counts[speed] = sum(s.advance(0.02, "forward") for _ in range(20))
        assert s.time == pytest.approx(0.4 * speed)
    assert counts == {0.25: 10, 1: 40, 4: 160}
    with pytest.raises(ValueError, match="speed"):
        teacher().set_speed(2)


def test_advance_carries_fractions_and_caps_a_stall():
    s = teacher()
    assert [s.advance(1 / 300, None) for _ in range(6)] == [0, 0, 1, 0, 0, 1]
    assert s.advance(10.0, "forward") == 25  # at most 0.25 s of simulated time per call
    assert s.advance(0.0, "forward") == 0
    with pytest.raises(ValueError):
        s.advance(-1.0, None)


def test_modes():
    s = teacher()
    assert s.toggle_mode() == "watch" and s.mode == "watch"
    assert s.toggle_mode() == "teach"
    s.set_mode("watch")
    assert s.mode == "watch"
    with pytest.raises(ValueError, match="mode"):
        s.set_mode("drive")
    with pytest.raises(ValueError, match="mode"):
        teacher(mode="drive")


def test_a_recording_is_written_during_the_session_and_loads(tmp_path):
    path = tmp_path / "run.jsonl"
    s = teacher(record=path)
    assert s.recording == path and path.exists()
    for _ in range(40):
        s.step("forward")
    for _ in range(10):
        s.step(None)  # idle: no samples
    for _ in range(20):
        s.step("left")
    live = load_recording(path)  # readable while the session still runs
    assert len(live) == 60
    s.close()
    rec = load_recording(path)
    assert len(rec) == 60 and rec.command == ["forward"] * 40 + ["left"] * 20
    np.testing.assert_allclose(rec.w[-1], s.network.weights)
    np.testing.assert_allclose(rec.b[-1], s.network.bias)


def test_reset_restarts_from_the_start_keeping_the_weights(tmp_path):
    path = tmp_path / "run.jsonl"
    s = teacher(record=path)
    for _ in range(80):
        s.step("forward")
    learned = s.network
    s.set_speed(4)
    s.reset()
    assert s.samples == 0 and s.time == 0.0 and len(s.errors) == 0 and s.command is None
    np.testing.assert_array_equal(s.sim.pose[0], [1.0, 1.0, 0.0])
    assert s.path.shape == (1, 3)
    np.testing.assert_array_equal(s.network.weights, learned.weights)
    np.testing.assert_array_equal(s.network.bias, learned.bias)
    assert s.speed == 4 and s.mode == "teach"
    assert s.recording == tmp_path / "run-2.jsonl"
    assert len(load_recording(path)) == 80  # the first run's file was finished
    for _ in range(5):
        s.step("right")
    s.reset()
    assert s.recording == tmp_path / "run-3.jsonl"
    s.close()
    second = load_recording(tmp_path / "run-2.jsonl")
    assert len(second) == 5
    np.testing.assert_allclose(second.header["initial_weights"], learned.weights)
    assert len(load_recording(tmp_path / "run-3.jsonl")) == 0


def test_reset_without_recording_records_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    s = teacher()
    s.step("forward")
    s.reset()
    assert s.recording is None and list(tmp_path.iterdir()) == []


def test_save_and_load_controller_round_trip(tmp_path):
    s = teacher()
    for _ in range(60):
        s.step("left")
    saved = s.save_controller(tmp_path / "out" / "taught.yaml")
    assert saved == tmp_path / "out" / "taught.yaml" and saved.exists()
    net = hg.load_controller(str(saved))
    np.testing.assert_allclose(net.weights, s.network.weights)
    np.testing.assert_allclose(net.bias, s.network.bias)

    s.load_controller("paper-fig2")
    np.testing.assert_array_equal(s.network.weights, FIG2_WEIGHTS)
    assert s.samples == 0 and s.time == 0.0
    s.load_controller(saved)
    np.testing.assert_allclose(s.network.weights, net.weights)
    s.step("forward")  # and teaching continues from it
    assert s.samples == 1

    kept = params(s.network)
    with pytest.raises(ValueError, match="trains linear units"):
        s.load_controller("paper-fig4b")  # widrow-hoff cannot train threshold units
    np.testing.assert_array_equal(params(s.network), kept)
    assert s.samples == 1  # left as it was
    with pytest.raises(ConfigError, match="did you mean 'paper-fig2'"):
        s.load_controller("paper-fig9")


def test_default_recording_path_is_timestamped_in_utc(tmp_path):
    path = default_recording_path(tmp_path)
    assert path.parent == tmp_path
    assert re.fullmatch(r"teaching-\d{8}T\d{6}Z\.jsonl", path.name)
    assert default_recording_path().parent.name == ""
