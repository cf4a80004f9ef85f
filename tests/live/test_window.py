"""The live window, headless: synthetic keys, joystick and events drive the loop and its frames."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pygame
import pytest

from huntgather.cli import main
from huntgather.live.controls import default_bindings
from huntgather.live.render import ROBOT_COLOUR, Renderer, rgb_array
from huntgather.live.session import LiveSession
from huntgather.live.window import run_window
from huntgather.sim.network import Network
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import load_robot
from huntgather.sim.world import load_world
from huntgather.teach.recording import load_recording

WORLD = {
    "name": "corridor",
    "arena": {"width": 3.0, "height": 3.0},
    "obstacles": [
        {"shape": "disc", "x": 1.5, "y": 1.6, "radius": 0.2},
        {"shape": "segment", "from": [0.2, 2.6], "to": [1.4, 2.6]},
        {"shape": "polygon", "points": [[2.3, 0.3], [2.8, 0.3], [2.8, 0.7]]},
    ],
    "targets": [{"x": 2.2, "y": 1.1}, {"x": 0.6, "y": 2.2}],
    "start": {"x": 0.6, "y": 1.5, "heading_deg": 0},
}
INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
FRAME_MS = 1000.0 / 60.0


class FakeClock:
    """A clock whose every frame lasts exactly 1/60 s, so tests step exactly."""

    def tick(self, fps: int = 0) -> float:
        return FRAME_MS


class FakeStick:
    """A joystick with fixed axes and buttons."""

    def __init__(self, axes: dict[int, float] | None = None, buttons: set[int] | None = None):
        self.axes, self.buttons = axes or {}, buttons or set()

    def get_name(self) -> str:
        return "Fake Pad"

    def get_numaxes(self) -> int:
        return 4

    def get_axis(self, i: int) -> float:
        return self.axes.get(i, 0.0)

    def get_numbuttons(self) -> int:
        return 8

    def get_button(self, i: int) -> bool:
        return i in self.buttons


BINDINGS = default_bindings()


def key_for(action: str) -> str:
    """A key bound to a window action in the default bindings."""
    return next(k for k, a in BINDINGS.mode.items() if a == action)


def drive_key(command: str) -> str:
    return next(k for k, c in BINDINGS.drive.items() if c == command)


FORWARD, REVERSE, TAKEOVER = drive_key("forward"), drive_key("reverse"), key_for("takeover")


def make_session(mode: str = "teach", record: Path | None = None) -> LiveSession:
    net = Network("linear", list(INPUTS), [[0.0] * 4] * 2, [0.0, 0.0])
    return LiveSession(
        load_world(WORLD), load_robot(), net, "widrow-hoff", 0.05, record=record, mode=mode
    )


def run(session, keys=(), seconds: float | None = 0.5, **kw) -> dict:
    pressed = kw.pop("pressed", lambda: set(keys))
    kw.setdefault("joystick", None)
    return run_window(
        session, BINDINGS, max_seconds=seconds, clock=FakeClock(), pressed=pressed, **kw
    )


def post_key(name: str) -> None:
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=pygame.key.key_code(name), mod=0))


def test_forward_key_moves_the_robot_along_its_heading():
    session = make_session()
    x0, y0, _ = session.sim.pose[0]
    stats = run(session, {FORWARD}, seconds=0.5)
    x1, y1, _ = session.sim.pose[0]
    assert stats["sim_seconds"] == pytest.approx(0.5)
    assert stats["frames"] == 30
    assert x1 - x0 == pytest.approx(0.3 * 0.5, rel=0.05)  # max wheel speed 0.3 m/s
    assert y1 == pytest.approx(y0, abs=1e-9)


def test_joystick_axis_drives_and_the_keyboard_wins():
    js = BINDINGS.joystick
    stick = FakeStick({js.forward_axis: run_axes("forward")})
    session = make_session()
    x0 = session.sim.pose[0, 0]
    run(session, (), seconds=0.3, joystick=stick)
    x1 = session.sim.pose[0, 0]
    assert x1 > x0 + 0.05
    session = make_session()
    run(session, {REVERSE}, seconds=0.3, joystick=stick)
    assert session.sim.pose[0, 0] < x0 - 0.05


def run_axes(command: str) -> float:
    """The forward-axis deflection that the bindings read as command."""
    from huntgather.live.controls import command_from_axes

    return next(y for y in (-1.0, 1.0) if command_from_axes(0.0, y, BINDINGS) == command)


def test_weights_change_in_teach_mode_and_not_in_watch_mode():
    teach = make_session("teach")
    w0, b0 = teach.network.weights.copy(), teach.network.bias.copy()
    run(teach, {FORWARD}, seconds=0.3)
    assert teach.samples > 0
    assert not np.array_equal(teach.network.weights, w0)
    assert not np.array_equal(teach.network.bias, b0)

    watch = make_session("watch")
    w0, b0 = watch.network.weights.copy(), watch.network.bias.copy()
    run(watch, {FORWARD}, seconds=0.3)
    assert watch.samples == 0
    np.testing.assert_array_equal(watch.network.weights, w0)
    np.testing.assert_array_equal(watch.network.bias, b0)


def test_takeover_learns_only_while_held():
    session = make_session("watch")
    frame = {"n": 0}
    seen: dict[int, int] = {}

    def pressed():
        return {FORWARD, TAKEOVER} if frame["n"] < 15 else {FORWARD}

    def on_frame(n, s, surface):
        frame["n"] = n
        seen[n] = s.samples

    run(session, pressed=pressed, on_frame=on_frame, seconds=0.5)
    assert seen[15] > 0
    assert seen[30] == seen[15]
    # a held take-over button works like the key
    session = make_session("watch")
    button = next(b for b, a in BINDINGS.joystick.buttons.items() if a == "takeover")
    run(session, {FORWARD}, seconds=0.2, joystick=FakeStick(buttons={button}))
    assert session.samples > 0


def test_recording_is_written_and_loads(tmp_path):
    path = tmp_path / "live.jsonl"
    session = make_session(record=path)
    run(session, {FORWARD}, seconds=0.3)
    rec = load_recording(path)
    assert len(rec) == session.samples > 0
    w, b = rec.weights_at(len(rec))
    np.testing.assert_array_equal(w, session.network.weights)
    np.testing.assert_array_equal(b, session.network.bias)


def test_mode_keys_and_buttons_act_through_events(tmp_path):
    session = make_session(record=tmp_path / "rec.jsonl")
    renderer = Renderer(session.world, session.robot)
    toggle = next(b for b, a in BINDINGS.joystick.buttons.items() if a == "toggle-mode")
    script = {
        1: lambda: post_key(key_for("speed-4")),
        2: lambda: post_key(key_for("watch")),
        3: lambda: pygame.event.post(
            pygame.event.Event(pygame.JOYBUTTONDOWN, button=toggle, joy=0, instance_id=0)
        ),
        4: lambda: post_key(key_for("help")),
        5: lambda: post_key(key_for("save")),
        6: lambda: post_key(key_for("pause")),
        7: lambda: post_key(key_for("quit")),
    }
    state: dict[int, tuple] = {}

    def on_frame(n, s, surface):
        state[n] = (s.mode, s.speed, s.paused)
        script.get(n, lambda: None)()

    stats = run(session, seconds=None, on_frame=on_frame, renderer=renderer)
    assert stats["frames"] == 7  # the quit key ends the loop before frame 8 is drawn
    assert state[2][1] == 4.0 and state[3][0] == "watch" and state[4][0] == "teach"
    assert renderer.show_help
    assert session.paused
    saved = list(tmp_path.glob("controller-*.yaml"))
    assert len(saved) == 1
    np.testing.assert_array_equal(load_controller(str(saved[0])).weights, session.network.weights)


def test_quit_ends_the_loop_cleanly(monkeypatch):
    session = make_session()
    closed = []
    real_close = session.close
    monkeypatch.setattr(session, "close", lambda: (closed.append(1), real_close()))

    def on_frame(n, s, surface):
        pygame.event.post(pygame.event.Event(pygame.QUIT))

    stats = run(session, seconds=None, on_frame=on_frame)
    assert stats["frames"] == 1
    assert closed == [1]
    assert not pygame.display.get_init()

    session = make_session()
    monkeypatch.setattr(session, "close", lambda: closed.append(2))

    def boom(n, s, surface):
        raise RuntimeError("boom")

    with pytest.raises(RuntimeError, match="boom"):
        run(session, seconds=None, on_frame=boom)
    assert closed == [1, 2]
    assert not pygame.display.get_init()


def test_rgb_frame_shows_the_robot_where_the_simulation_has_it():
    session = make_session()
    for command in ["forward"] * 60 + ["left"] * 40 + ["forward"] * 30:
        session.step(command)
    renderer = Renderer(session.world, session.robot)
    image = rgb_array(renderer.frame(session))
    assert image.dtype == np.uint8 and image.shape == (700, 1100, 3)
    robot = session.robot
    cx, cy = robot.body_centre(session.sim.pose[0])
    px, py = renderer.world_to_px(float(cx), float(cy))
    assert tuple(image[py, px]) == ROBOT_COLOUR
    far_x, far_y = renderer.world_to_px(float(cx) - 0.5, float(cy) - 0.5)
    assert tuple(image[far_y, far_x]) != ROBOT_COLOUR
    # every pixel of the robot's colour lies on its body disc
    ys, xs = np.nonzero(np.all(image == ROBOT_COLOUR, axis=-1))
    r_px = robot.config.body_radius * renderer.scale
    assert len(xs) > 0.5 * np.pi * r_px**2
    assert np.hypot(xs - px, ys - py).max() <= r_px + 1.5
    session.close()


def test_drive_without_a_display_says_so_and_exits_2(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["SDL_VIDEODRIVER"] = "x11"
    done = subprocess.run(
        [sys.executable, "-m", "huntgather.cli", "drive", "--max-seconds", "1"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "display" in lines[0] and lines[0].startswith("error:")
    assert list(tmp_path.iterdir()) == []  # no recording left behind


def _main(argv, capsys) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as stop:
        main(argv)
    out, err = capsys.readouterr()
    return int(stop.value.code or 0), out, err


def test_drive_command_runs_headless_and_records(tmp_path, capsys):
    record = tmp_path / "drive.jsonl"
    code, out, err = _main(["drive", "--max-seconds", "0.2", "--record", str(record)], capsys)
    assert code == 0, err
    assert "simulated" in out and str(record) in out
    assert len(load_recording(record)) == 0  # nobody pressed a key

    code, _, err = _main(["drive", "--mode", "drive"], capsys)
    assert code == 2 and err.startswith("error: --mode")
    code, _, err = _main(["drive", "--world", str(tmp_path / "none.yaml"), "--no-record"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    code, _, err = _main(["drive", "--record", str(record)], capsys)
    assert code == 2 and "already exists" in err
