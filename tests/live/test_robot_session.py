"""The live window's session over a RobotIO (here `SimulatedIO`): teaching a robot with no map."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pygame
import pytest

from huntgather.bridge import SimulatedIO
from huntgather.bridge.protocol import encode_frame
from huntgather.cli import main
from huntgather.live.controls import default_bindings
from huntgather.live.render import Renderer, rgb_array
from huntgather.live.robot_session import RobotSession
from huntgather.live.window import run_window
from huntgather.sim.network import Network
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import load_robot
from huntgather.sim.world import load_world
from huntgather.teach.commands import targets_from_wheels
from huntgather.teach.defaults import WINDOW_LESSON
from huntgather.teach.recording import load_recording
from huntgather.teach.rules import RULES, rule_for_units

ROOT = Path(__file__).resolve().parents[2]
CORGI = str(ROOT / "robots" / "corgi.yaml")

INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
WORLD = {
    "arena": {"width": 4.0, "height": 4.0},
    "obstacles": [{"shape": "disc", "x": 2.2, "y": 2.0, "radius": 0.3}],
    "start": {"x": 1.0, "y": 2.0, "heading_deg": 0},
}
BINDINGS = default_bindings()
FORWARD = next(k for k, c in BINDINGS.drive.items() if c == "forward")
TAKEOVER = next(k for k, a in BINDINGS.mode.items() if a == "takeover")


class FakeClock:
    def tick(self, fps: int = 0) -> float:
        return 1000.0 / 60.0


def make(mode: str = "teach", record=None, net: Network | None = None, delay: float = 0.0):
    robot = load_robot()
    io = SimulatedIO(load_world(WORLD), robot, seed=0)
    net = net or Network("linear", list(INPUTS), np.zeros((2, 4)), [0.0, 0.0])
    return io, RobotSession(
        io, robot, net, "widrow-hoff", 0.05, record=record, mode=mode, delay=delay
    )


class StaleEveryThird:
    """A SimulatedIO whose every third read by the session gives the last frame again.

    `fresh` keeps (time, readings) of every fresh frame handed out, in order; everything else
    is the SimulatedIO's.
    """

    def __init__(self, io: SimulatedIO) -> None:
        self.io = io
        self.reads = 0
        self.given = None
        self.fresh: list[tuple[float, tuple[float, ...]]] = []

    def __getattr__(self, name: str):
        return getattr(self.io, name)

    def read_frame(self):
        self.reads += 1
        if self.given is not None and self.reads % 3 == 0:
            return self.given
        frame = self.io.read_frame()
        if frame is not self.given:
            self.fresh.append((self.io.clock(), frame.readings))
            self.given = frame
        return frame


def changed(session: RobotSession, w0: np.ndarray, b0: np.ndarray) -> bool:
    net = session.network
    return not (np.array_equal(net.weights, w0) and np.array_equal(net.bias, b0))


def run_seconds(session: RobotSession, seconds: float, command, takeover=False) -> int:
    ticks = 0
    for _ in range(round(seconds * 60)):
        ticks += session.advance(1 / 60, command, takeover)
    return ticks


def test_the_interface_before_anything_runs():
    _io, s = make()
    assert s.world is None and s.sim is None and s.dt == pytest.approx(1 / 8)
    assert s.speed == 1.0 and s.gathered == 0 and s.collisions == 0 and s.samples == 0
    np.testing.assert_array_equal(s.readings, np.zeros(load_robot().n_sensors))
    assert s.path.shape == (1, 3) and s.targets is None
    s.set_speed(1.0)
    with pytest.raises(ValueError, match="real time"):
        s.set_speed(4.0)
    with pytest.raises(ValueError):
        s.set_mode("drive")


def test_teach_mode_with_forward_learns_and_drives(tmp_path):
    path = tmp_path / "robot.jsonl"
    io, s = make(record=path)
    w0, b0 = s.network.weights.copy(), s.network.bias.copy()
    ticks = run_seconds(s, 2.0, "forward")
    assert ticks == pytest.approx(16, abs=1)
    assert s.samples == ticks and s.command == "forward"
    assert changed(s, w0, b0) and len(s.errors) == s.samples
    assert io.pose[0] > 1.0 + 0.3  # the simulated robot moved forward
    assert s.time == pytest.approx(2.0, abs=0.15)
    assert len(s.path) > 100
    s.close()
    rec = load_recording(path)
    assert len(rec) == s.samples and rec.header["notes"]["driver"] == "live-robot"
    assert np.all(io.motors == 0)  # close stops the motors
    assert not io.closed  # ... but leaves the io to its owner


def test_teach_mode_without_a_command_holds_still_and_learns_nothing():
    io, s = make()
    run_seconds(s, 1.0, None)
    assert s.samples == 0
    np.testing.assert_allclose(io.pose, [1.0, 2.0, 0.0], atol=1e-9)


def test_watch_mode_lets_the_network_drive_and_learns_nothing():
    net = Network("linear", list(INPUTS), np.zeros((2, 4)), [0.5, 0.5])
    io, s = make("watch", net=net)
    w0, b0 = s.network.weights.copy(), s.network.bias.copy()
    run_seconds(s, 1.0, "left")  # a command without take-over is ignored
    assert s.samples == 0 and not changed(s, w0, b0) and s.command is None
    assert io.pose[0] > 1.05  # the network (bias forward) drove


def test_takeover_learns_only_while_held():
    _io, s = make("watch")
    run_seconds(s, 0.5, "forward", takeover=False)
    assert s.samples == 0
    run_seconds(s, 0.5, "forward", takeover=True)
    held = s.samples
    assert held > 0 and s.takeover
    assert all(s.learning.log["cmd"][i] == "forward" for i in range(held))
    run_seconds(s, 0.5, "forward", takeover=False)
    assert s.samples == held


@pytest.mark.parametrize(
    "motors", [None, [[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0]]], ids=["2-units", "4-units"]
)
def test_graded_wheels_teach_linear_units_the_targets_from_wheels(tmp_path, motors):
    path = tmp_path / "graded.jsonl"
    units = 2 if motors is None else 4
    net = Network("linear", list(INPUTS), np.zeros((units, 4)), np.zeros(units), motors=motors)
    io, s = make(record=path, net=net)
    assert s.takes_graded
    asked = [np.array([0.6, 0.2]), np.array([1.5, -0.3])]  # the second is clipped to 1
    for wheels in asked:
        taken = s.samples
        run_seconds(s, 1.0, wheels)
        assert s.samples > taken and s.command == "graded"
        np.testing.assert_array_equal(s.wheels, np.clip(wheels, -1, 1))
        zeta = targets_from_wheels(net.motors, False, np.clip(wheels, -1, 1))
        np.testing.assert_allclose(s.targets, zeta)
        np.testing.assert_allclose(io.motors[0], np.clip(wheels, -1, 1), atol=1e-12)  # driven
    s.close()
    rec = load_recording(path)
    assert len(rec) == s.samples and set(rec.command) == {"graded"}
    assert rec.wheels is not None
    for i in range(len(rec)):
        zeta = targets_from_wheels(net.motors, False, rec.wheels[i])
        np.testing.assert_array_equal(rec.zeta[i], zeta)
    np.testing.assert_array_equal(rec.wheels[0], [0.6, 0.2])
    np.testing.assert_array_equal(rec.wheels[-1], [1.0, -0.3])
    if motors is None:
        np.testing.assert_array_equal(rec.zeta[-1], [1.0, -0.3])  # one unit per wheel: the wheels


def test_graded_wheels_teach_threshold_units_on_from_half_speed(tmp_path):
    robot = load_robot(CORGI)
    net = load_controller("corgi-fig7")  # threshold units, M = [[1, -1, 0, 0], [0, 0, 1, -1]]
    io = SimulatedIO(load_world(WORLD), robot, seed=1)
    path = tmp_path / "corgi.jsonl"
    s = RobotSession(io, robot, net, "perceptron", 0.5, record=path)
    cases = [  # (wheels, the unit targets: left forward, left back, right forward, right back)
        ([0.5, 0.5], [1, 0, 1, 0]),
        ([0.49, 0.49], [0, 0, 0, 0]),
        ([-0.6, 0.7], [0, 1, 1, 0]),
        ([-0.5, -1.0], [0, 1, 0, 1]),
        ([0.3, -0.2], [0, 0, 0, 0]),
    ]
    spans = []
    for wheels, _ in cases:
        first = s.samples
        run_seconds(s, 0.5, np.array(wheels))
        spans.append((first, s.samples))
        assert s.samples > first
    s.close()
    rec = load_recording(path)
    assert set(rec.command) == {"graded"} and set(np.unique(rec.zeta)) <= {0.0, 1.0}
    for (wheels, zeta), (a, b) in zip(cases, spans, strict=True):
        np.testing.assert_array_equal(rec.zeta[a:b], np.tile(zeta, (b - a, 1)))
        np.testing.assert_array_equal(rec.wheels[a:b], np.tile(wheels, (b - a, 1)))


def test_the_delay_pairs_each_target_with_the_readings_k_fresh_ticks_before(tmp_path):
    robot = load_robot()
    io = StaleEveryThird(SimulatedIO(load_world(WORLD), robot, seed=0))
    net = Network("linear", list(INPUTS), np.zeros((2, 4)), [0.0, 0.0])
    path = tmp_path / "late.jsonl"
    s = RobotSession(io, robot, net, "least-squares", 1.0, record=path, delay=0.25)
    k = s.delay_ticks
    assert k == 2  # 0.25 s at 8 ticks a second
    ticks = run_seconds(s, 4.0, np.array([0.8, 0.6]))
    s.close()
    fresh = io.fresh
    assert 0 < len(fresh) < ticks  # every third tick had no fresh frame
    rec = load_recording(path)
    assert len(rec) == len(fresh) - k and rec.header["notes"]["delay"] == 0.25
    index = [robot.names.index(n) for n in INPUTS]
    seen = np.array([np.asarray(r)[index] for _, r in fresh])
    np.testing.assert_array_equal(rec.x, seen[: len(rec)])  # the readings of k fresh ticks before
    np.testing.assert_allclose(rec.t, [t for t, _ in fresh[k:]], atol=1e-9)  # at the target's tick
    assert not np.array_equal(rec.x, seen[k:])  # the robot moved: the delay is seen in the pairs


def test_the_delay_starts_again_with_the_session_and_idle_ticks_count_as_seen():
    _io, s = make(delay=0.25)
    ticks = run_seconds(s, 1.0, "forward")
    assert s.samples == ticks - 2  # the first two ticks had nothing seen 0.25 s before
    s.reset()
    assert s.advance(0.0, "forward") == 1 and s.samples == 0  # what was seen before is gone
    held = run_seconds(s, 0.5, None)  # held still, but seeing
    assert held >= 2 and s.samples == 0
    idle = s.readings[s.learning.index].copy()  # standing still, it reads the same throughout
    assert s.advance(s.dt, "forward") == 1 and s.samples == 1  # learned with the idle readings
    np.testing.assert_array_equal(s.learning.log["x"][0], idle)


@pytest.mark.parametrize("delay", [-0.1, 2.5, float("nan")])
def test_a_delay_out_of_range_is_refused_with_the_limit(tmp_path, delay):
    path = tmp_path / "r.jsonl"
    with pytest.raises(ValueError, match="delay") as refused:
        make(record=path, delay=delay)
    assert any(
        limit in str(refused.value)
        for limit in ("greater than or equal to 0", "less than or equal to 2", "finite number")
    )
    assert not path.exists()  # refused before anything was recorded


def test_pause_stops_the_motors_and_reset_keeps_the_weights(tmp_path):
    io, s = make(record=tmp_path / "r.jsonl")
    run_seconds(s, 0.5, "forward")
    assert s.toggle_pause() and np.all(io.motors == 0)
    assert s.advance(1.0, "forward") == 0
    assert not s.toggle_pause()
    w = s.network.weights.copy()
    s.reset()
    assert s.samples == 0 and s.recording == tmp_path / "r-2.jsonl"
    np.testing.assert_array_equal(s.network.weights, w)
    assert s.time == pytest.approx(0.0)
    saved = s.save_controller(tmp_path / "c.yaml")
    s.load_controller(saved)
    np.testing.assert_allclose(s.network.weights, w)
    s.close()


def test_a_controller_the_rule_cannot_train_leaves_the_session_as_it_was(tmp_path):
    _io, s = make(record=tmp_path / "r.jsonl")
    run_seconds(s, 0.5, "forward")
    held, w = s.samples, s.network.weights.copy()
    with pytest.raises(ValueError, match="trains linear units"):
        s.load_controller("paper-fig4b")  # widrow-hoff cannot train threshold units
    assert s.samples == held and s.recording == tmp_path / "r.jsonl"
    np.testing.assert_array_equal(s.network.weights, w)
    run_seconds(s, 0.5, "forward")  # and teaching goes on in the same recording
    taken = s.samples
    assert taken > held
    s.reset()
    assert s.recording == tmp_path / "r-2.jsonl"
    s.close()
    assert len(load_recording(tmp_path / "r.jsonl").t) == taken


def test_a_robot_centred_frame_is_drawn_without_a_map():
    _io, s = make()
    run_seconds(s, 0.5, "forward")
    surface = Renderer(None, load_robot()).frame(s)
    assert isinstance(surface, pygame.Surface)
    rgb = rgb_array(surface)
    assert rgb.dtype == np.uint8 and rgb.shape == (700, 1100, 3)
    s.close()


def test_the_window_teaches_a_robot_through_the_bridge():
    io, s = make()
    w0, b0 = s.network.weights.copy(), s.network.bias.copy()
    stats = run_window(
        s,
        BINDINGS,
        max_seconds=1.0,
        clock=FakeClock(),
        pressed=lambda: {FORWARD},
        joystick=None,
    )
    assert stats["sim_seconds"] == pytest.approx(1.0, abs=0.13)
    assert s.samples > 0 and changed(s, w0, b0)
    assert io.pose[0] > 1.1


def test_the_window_drives_a_robot_with_graded_keys_that_ramp_the_wheels():
    io, s = make()
    shown: list = []
    run_window(
        s,
        BINDINGS,
        max_seconds=1.5,
        clock=FakeClock(),
        pressed=lambda: {FORWARD},
        joystick=None,
        on_frame=lambda n, session, surface: shown.append(session.wheels),
    )
    assert BINDINGS.keys == "graded"
    log = s.learning.log
    assert s.samples > 8 and set(log["cmd"]) == {"graded"}
    left = np.array(log["zeta"])[:, 0]
    assert left[0] < 0.2 and left[-1] > 0.9  # from a crawl to nearly full speed in 1.5 s
    steps = np.diff(left)
    assert np.all(steps >= 0) and steps.max() < 0.2  # a little faster each tick: a ramp
    assert all(w is not None for w in shown[1:]) and shown[-1][0] > 0.9  # the panel's wheels
    assert io.pose[0] > 1.1


def test_the_window_in_watch_mode_learns_only_with_takeover_held():
    _io, s = make("watch")
    w0, b0 = s.network.weights.copy(), s.network.bias.copy()
    run_window(
        s, BINDINGS, max_seconds=0.5, clock=FakeClock(), pressed=lambda: {FORWARD}, joystick=None
    )
    assert s.samples == 0 and not changed(s, w0, b0)
    _io, s = make("watch")
    run_window(
        s,
        BINDINGS,
        max_seconds=0.5,
        clock=FakeClock(),
        pressed=lambda: {FORWARD, TAKEOVER},
        joystick=None,
    )
    assert s.samples > 0


def test_robot_teach_without_a_display_says_so_and_exits_2(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["SDL_VIDEODRIVER"] = "x11"
    done = subprocess.run(
        [sys.executable, "-m", "huntgather.cli", "robot", "--udp", "127.0.0.1:9", "--teach"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "display" in lines[0] and lines[0].startswith("error:")
    assert list(tmp_path.iterdir()) == []


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _teach_over_udp(tmp_path, monkeypatch, capsys, *options: str):
    """Run `robot --teach` over UDP against a fake board for 0.75 s of driving forward.

    Returns (exit code, stdout, stderr, recording path, the argv without the recording).
    """
    import huntgather.live.window as window

    robot = CORGI if "--robot" in options else None
    n_sensors = load_robot(robot).n_sensors
    board = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    board.bind(("127.0.0.1", 0))
    local = _free_udp_port()
    stop = threading.Event()

    def stream() -> None:  # a board sending frames at 50 Hz to the host's port
        seq = 1
        while not stop.is_set():
            board.sendto(encode_frame(seq, seq * 20, [0.5] * n_sensors), ("127.0.0.1", local))
            seq += 1
            time.sleep(0.02)

    real_run = window.run_window

    def short_run(session, bindings, **kw):
        kw.update(max_seconds=0.75, clock=FakeClock(), pressed=lambda: {FORWARD}, joystick=None)
        return real_run(session, bindings, **kw)

    monkeypatch.setattr(window, "run_window", short_run)
    thread = threading.Thread(target=stream, daemon=True)
    thread.start()
    record = tmp_path / "robot.jsonl"
    address = f"127.0.0.1:{board.getsockname()[1]}"
    argv = ["robot", "--udp", address, "--local-port", str(local), "--teach", *options]
    try:
        with pytest.raises(SystemExit) as exit_:
            main([*argv, "--record", str(record)])
    finally:
        stop.set()
        thread.join(timeout=2)
        board.close()
    out, err = capsys.readouterr()
    return int(exit_.value.code or 0), out, err, record, argv


def test_robot_teach_opens_the_window_over_udp_and_records(tmp_path, capsys, monkeypatch):
    code, out, err, record, argv = _teach_over_udp(tmp_path, monkeypatch, capsys, "--eta", "0.05")
    assert code == 0, err
    assert "samples" in out and str(record) in out
    rec = load_recording(record)
    assert len(rec) > 0 and rec.header["notes"]["pose"] == "unknown (zeros)"
    # paper-fig2's linear units: the window's lesson rule, the delay counted in ticks, graded keys
    assert rec.header["rule"] == WINDOW_LESSON["rule"] == "least-squares"
    assert rec.header["notes"]["delay"] == WINDOW_LESSON["delay"]
    assert rec.header["notes"]["learning"]["obstacle_weight"] == WINDOW_LESSON["obstacle_weight"]
    assert set(rec.command) == {"graded"} and rec.zeta[0, 0] < rec.zeta[-1, 0]
    with pytest.raises(SystemExit) as exit_:
        main([*argv, "--mode", "drive"])
    assert exit_.value.code == 2 and capsys.readouterr().err.startswith("error: --mode")


def test_robot_teach_picks_perceptron_for_a_threshold_controller(tmp_path, capsys, monkeypatch):
    options = ("--robot", CORGI, "--controller", "corgi-fig7", "--delay", "0")
    code, _out, err, record, argv = _teach_over_udp(tmp_path, monkeypatch, capsys, *options)
    assert code == 0, err
    rec = load_recording(record)
    assert rec.header["rule"] == "perceptron" and rec.header["eta"] == 0.5
    assert "delay" not in rec.header["notes"] and len(rec) > 0
    assert "obstacle_weight" not in rec.header["notes"]["learning"]  # least squares only
    assert set(np.unique(rec.zeta)) <= {0.0, 1.0}
    # a rule that cannot train threshold units is refused in one line, before any window opens
    with pytest.raises(SystemExit) as exit_:
        main([*argv, "--rule", "least-squares", "--no-record"])
    lines = capsys.readouterr().err.strip().splitlines()
    assert exit_.value.code == 2 and len(lines) == 1
    assert (
        lines[0] == "error: --rule least-squares trains linear units; the controller has threshold"
    )


def test_robot_teach_refuses_a_delay_out_of_range_with_the_limits_message(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["robot", "--udp", "127.0.0.1:9", "--teach", "--delay", "3", "--no-record"])
    err = capsys.readouterr().err.strip()
    assert exit_.value.code == 2
    assert err == "error: --delay: expected a finite number >= 0 and <= 2 (s), got 3"


def test_the_default_rule_fits_the_controllers_units():
    assert rule_for_units("linear") == WINDOW_LESSON["rule"] == "least-squares"
    assert rule_for_units("threshold") == "perceptron"
    assert rule_for_units(load_controller("paper-fig2").units) == "least-squares"
    assert rule_for_units(load_controller("corgi-fig7").units) == "perceptron"
    for units in ("linear", "threshold"):
        assert RULES[rule_for_units(units)][0] == units  # the rule trains those units
    with pytest.raises(ValueError, match="unknown unit type 'binary'"):
        rule_for_units("binary")


@pytest.mark.parametrize(
    "options",
    [
        ("--rule", "perceptron"),
        ("--eta", "0.1"),
        ("--delay", "0"),
        ("--obstacle-weight", "5"),
        ("--record", "lesson.jsonl"),
        ("--no-record",),
        ("--mode", "watch"),
        ("--average", "3"),
        ("--pocket",),
        ("--learning-rate", "invscaling"),
        ("--keep-rests",),
    ],
)
def test_robot_without_teach_refuses_a_lessons_options_in_one_line(options, capsys):
    """Without --teach nothing learns: a lesson's option is refused, not silently ignored."""
    with pytest.raises(SystemExit) as exit_:
        main(["robot", "--udp", "127.0.0.1:9", *options])
    err = capsys.readouterr().err.strip()
    assert exit_.value.code == 2
    assert (
        err == f"error: {options[0]} is an option of --teach; without it the controller only drives"
    )
