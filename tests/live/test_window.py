"""The live window, headless: synthetic keys, joystick and events drive the loop and its frames.

Sessions that take only the five plain commands run with plain keys; graded drives, rounds,
undo and the live score are checked against a stand-in that records what the window asks."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pygame
import pytest

from huntgather.cli import main
from huntgather.live.controls import default_bindings
from huntgather.live.palette import (
    FOG_SHADE,
    NETWORK_PATH,
    PATH_COLOUR,
    ROBOT_COLOUR,
    TARGET_COLOUR,
)
from huntgather.live.panel import ADVICE_WIDTH
from huntgather.live.render import DEFAULT_VIEW, Renderer, rgb_array
from huntgather.live.session import LiveSession
from huntgather.live.window import STICK_FAULT, STICK_LOST, VIDEO_EVERY, run_window
from huntgather.plots.video import VideoWriter
from huntgather.sim.network import Network
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import TARGET, load_robot
from huntgather.sim.world import load_world
from huntgather.teach.defaults import WINDOW_LESSON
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


GRADED = default_bindings()
BINDINGS = dataclasses.replace(GRADED, keys="plain")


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


def run(session, keys=(), seconds: float | None = 0.5, bindings=BINDINGS, **kw) -> dict:
    pressed = kw.pop("pressed", lambda: set(keys))
    kw.setdefault("joystick", None)
    return run_window(
        session, bindings, max_seconds=seconds, clock=FakeClock(), pressed=pressed, **kw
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


def test_drive_learns_with_the_obstacle_weight_by_default_and_checks_it(tmp_path, capsys):
    record = tmp_path / "drive.jsonl"
    code, _, err = _main(["drive", "--max-seconds", "0.1", "--record", str(record)], capsys)
    assert code == 0, err
    learning = load_recording(record).header["notes"]["learning"]
    assert learning["obstacle_weight"] == WINDOW_LESSON["obstacle_weight"] == 30.0
    for argv, message in [
        (["--obstacle-weight", "-1"], "error: --obstacle-weight: expected a finite number >= 0"),
        (["--obstacle-weight", "nan"], "error: --obstacle-weight: expected a finite number >= 0"),
        (
            ["--rule", "widrow-hoff", "--obstacle-weight", "5"],
            "error: --obstacle-weight is a least-squares option; --rule widrow-hoff has none",
        ),
    ]:
        code, _, err = _main(["drive", "--no-record", *argv], capsys)
        lines = err.strip().splitlines()
        assert code == 2 and len(lines) == 1 and lines[0].startswith(message), err
    # another rule learns without it unless told
    record = tmp_path / "wh.jsonl"
    argv = ["drive", "--max-seconds", "0.1", "--rule", "widrow-hoff", "--record", str(record)]
    code, _, err = _main(argv, capsys)
    assert code == 0, err
    assert "obstacle_weight" not in load_recording(record).header["notes"]["learning"]


# ------------------------------------------------------------------ graded and new controls
class Recorder:
    """A LiveSession that records the drives the window asks for (and holds the robot still),
    with the rounds, undo, live score and network outputs the window reads."""

    def __init__(self, mode: str = "teach", record: Path | None = None) -> None:
        self.inner = make_session(mode, record)
        self.drives: list = []
        self.round, self.rounds, self.undone = 1, 0, []
        self.network_outputs = np.array([0.25, -0.5])
        self.score = None
        self.path_drivers = None

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def advance(self, real_seconds, drive, takeover=False):
        self.drives.append(drive)
        return self.inner.advance(real_seconds, None, takeover)

    def new_round(self):
        self.rounds += 1
        self.round += 1

    def undo(self, seconds=3.0):
        self.undone.append(seconds)


def script_run(session, script, frames, **kw):
    """Run `frames` frames; script[n]() is called after frame n (e.g. to post a key)."""
    return run(session, seconds=frames / 60, on_frame=lambda n, s, f: script.get(n, int)(), **kw)


def test_graded_keys_reach_the_session_as_ramping_wheel_targets():
    session = Recorder()
    frame = {"n": 0}

    def pressed():
        return {FORWARD} if frame["n"] < 30 else set()

    run(
        session,
        pressed=pressed,
        seconds=2.0,
        bindings=GRADED,
        on_frame=lambda n, s, f: frame.update(n=n),
    )
    drives = session.drives
    assert all(isinstance(d, np.ndarray) for d in drives[:30])
    np.testing.assert_allclose(drives[29], [0.5, 0.5])  # 30 frames of Up at 1.0/s
    assert drives[0][0] < drives[10][0] < drives[29][0]  # a ramp, not on/off
    assert drives[-1] is None  # let go, eased back to 0: nothing asked


def test_the_stick_drives_graded_and_the_keyboard_wins():
    js = GRADED.joystick
    session = Recorder()
    run(session, seconds=0.1, bindings=GRADED, joystick=FakeStick({js.forward_axis: -1.0}))
    np.testing.assert_allclose(session.drives[-1], [1.0, 1.0])
    session = Recorder()
    stick = FakeStick({js.forward_axis: -1.0, js.turn_axis: -0.5})
    run(session, {REVERSE}, seconds=0.1, bindings=GRADED, joystick=stick)
    assert session.drives[-1][0] < 0 and session.drives[-1][1] < 0  # reverse, from the keys
    session = Recorder()
    run(session, seconds=0.1, bindings=GRADED, joystick=FakeStick({js.turn_axis: -1.0}))
    left, right = session.drives[-1]
    assert right > left  # left on the stick turns left


class BrokenStick(FakeStick):
    def get_axis(self, i: int) -> float:
        raise pygame.error("Joystick not initialized")


def test_a_nan_or_vanished_stick_reads_as_centred_with_one_message():
    js = GRADED.joystick
    session = Recorder()
    renderer = Renderer(session.world, session.robot)
    seen = []
    run(
        session, seconds=0.2, bindings=GRADED, renderer=renderer,
        joystick=FakeStick({js.forward_axis: float("nan")}),
        on_frame=lambda n, s, f: seen.append(renderer.message),
    )  # fmt: skip
    assert seen[0] == STICK_FAULT and set(session.drives) == {None}
    session = Recorder()
    renderer = Renderer(session.world, session.robot)
    seen = []
    run(
        session, seconds=0.2, bindings=GRADED, renderer=renderer, joystick=BrokenStick(),
        on_frame=lambda n, s, f: seen.append((renderer.message, renderer.joystick)),
    )  # fmt: skip
    assert seen[0] == (STICK_LOST, None) and set(session.drives) == {None}


def test_round_undo_view_keys_and_screenshot_keys(tmp_path, capsys):
    session = Recorder(record=tmp_path / "rec.jsonl")
    renderer = Renderer(session.world, session.robot, view="auto")
    seen = {}
    script = {
        1: lambda: post_key("n"),
        2: lambda: post_key("u"),
        3: lambda: post_key("backspace"),
        4: lambda: post_key("e"),
        5: lambda: post_key("g"),
        6: lambda: post_key("f12"),
        7: lambda: post_key("f12"),
    }

    def on_frame(n, s, f):
        seen[n] = (renderer.view_now(s), renderer.drive.scheme, renderer.message)
        script.get(n, int)()

    run(session, {FORWARD}, seconds=10 / 60, bindings=GRADED, renderer=renderer, on_frame=on_frame)
    assert session.rounds == 1 and session.round == 2 and seen[2][2] == "round 2"
    assert session.undone == [3.0, 3.0]
    assert seen[1][0] == DEFAULT_VIEW == "robot" and seen[5][0] == "map"
    assert seen[5][1] == "graded" and seen[6][1] == "plain"
    assert session.drives[-1] == "forward"  # plain keys after the switch
    shots = sorted(tmp_path.glob("screenshot-*.png"))
    assert len(shots) == 2  # the second, in the same second, is numbered rather than overwrite
    image = pygame.image.load(str(shots[0]))
    assert image.get_size() == renderer.size
    assert f"screenshot: {shots[0]}" in capsys.readouterr().out


class _WithoutRounds:
    """A session without rounds or undo (a robot's session, say): everything else passes on."""

    def __init__(self, session: LiveSession) -> None:
        self._session = session

    def __getattr__(self, name: str):
        if name in ("new_round", "undo"):
            raise AttributeError(name)
        return getattr(self._session, name)


def test_a_session_without_rounds_or_undo_says_so():
    session = _WithoutRounds(make_session())
    renderer = Renderer(session.world, session.robot)
    script_run(session, {1: lambda: post_key("n"), 3: lambda: post_key("u")}, 4, renderer=renderer)
    assert "not available" in renderer.message


def test_the_live_session_takes_rounds_undo_and_graded_drive():
    session = make_session()
    renderer = Renderer(session.world, session.robot)
    script_run(session, {1: lambda: post_key("n")}, 3, renderer=renderer)
    assert session.round == 1


def _two_views():
    session = make_session()
    for command in ["forward"] * 40:
        session.step(command)
    renderer = Renderer(session.world, session.robot)
    views = {}
    for view in ("map", "robot"):
        renderer.view = view
        views[view] = rgb_array(renderer.frame(session)).astype(int)
    return session, renderer, views


def test_the_robots_eye_view_draws_a_ball_a_target_sector_touches_whole():
    """A ball whose centre lies just outside the target sectors but whose rim is inside is
    drawn whole over the fog (a person sees a ball, not a sliver); one wholly outside is not."""
    robot = load_robot()
    k = int(np.flatnonzero(robot.kind == TARGET)[0])
    mx, my = (float(v) for v in robot.mount[k])
    edge = float(np.max(np.abs(robot.direction[robot.kind == TARGET]))) + float(robot.half_beam[k])
    bearing, dist, radius = edge + np.radians(2.0), 0.5, 0.04  # rim reaches 2.6 deg inside
    start = {"x": 1.0, "y": 2.0, "heading_deg": 0}
    ball = {"x": 1.0 + mx + dist * np.cos(bearing), "y": 2.0 + my + dist * np.sin(bearing)}
    far = {"x": 1.0 + mx + dist * np.cos(bearing + 0.5), "y": 2.0 + dist * np.sin(bearing + 0.5)}
    world = load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "targets": [{**ball, "radius": radius}, {**far, "radius": radius}],
            "start": start,
        }
    )
    net = Network("linear", list(INPUTS), [[0.0] * 4] * 2, [0.0, 0.0])
    session = LiveSession(world, robot, net, "widrow-hoff", 0.05)
    renderer = Renderer(session.world, robot)
    renderer.view = "robot"
    np.testing.assert_array_equal(renderer.balls_in_view(session.sim, session.sim.pose[0]), [0])
    image = rgb_array(renderer.frame(session))
    for target, colour in ((ball, TARGET_COLOUR), (far, (FOG_SHADE,) * 3)):
        px, py = renderer.world_to_px(target["x"], target["y"])
        assert tuple(image[py, px]) == colour
    session.close()


def test_the_robots_eye_view_fogs_everything_outside_the_sensors_sectors():
    session, renderer, views = _two_views()
    pose = session.sim.pose[0]
    robot = session.robot
    x, y, th = pose
    mx = float(robot.mount[0, 0])
    ahead = (x + (mx + 0.5) * np.cos(th), y + (mx + 0.5) * np.sin(th))  # in every sector
    behind = (x - 0.6 * np.cos(th), y - 0.6 * np.sin(th))  # in none
    px, py = renderer.world_to_px(*ahead)
    np.testing.assert_array_equal(views["robot"][py, px], views["map"][py, px])
    bx, by = renderer.world_to_px(*behind)
    np.testing.assert_array_equal(views["robot"][by, bx], [FOG_SHADE] * 3)  # flat: nothing shows
    # the panel is never fogged, and the robot itself is drawn over the fog
    np.testing.assert_array_equal(views["robot"][:, 700:], views["map"][:, 700:])
    cx, cy = renderer.world_to_px(*(float(v) for v in robot.body_centre(pose)))
    assert tuple(views["robot"][cy, cx]) == ROBOT_COLOUR
    # fogged pixels: most of the arena
    arena = slice(20, 680), slice(20, 620)
    fogged = np.all(views["robot"][arena] == FOG_SHADE, axis=-1)
    assert 0.6 < fogged.mean() < 0.98
    session.close()


def _panel_texts(session) -> list[str]:
    renderer = Renderer(session.world, session.robot)
    texts = []
    real = renderer._text

    def spy(text, pos, *a, **k):
        texts.append(text)
        return real(text, pos, *a, **k)

    renderer._text = spy
    renderer.frame(session)
    return texts


def test_the_panel_shows_the_networks_v_beside_the_teachers_targets():
    session = Recorder()
    session.inner.step("forward")  # targets ζ = the forward command's (1, 1)
    np.testing.assert_array_equal(session.inner.outputs, session.inner.targets)  # today's V = ζ
    texts = _panel_texts(session)
    assert "V +0.25   ζ +1.00" in texts and "V -0.50   ζ +1.00" in texts
    for name in session.robot.names:
        assert name in texts
    assert "live score" not in " ".join(texts)
    assert "round 1" in " ".join(texts)
    for label in ("robot", "obstacle", "ball", "obstacle beam", "target beam", "network's path"):
        assert label in texts
    session.score = {
        "gathered": 0.4, "collisions": 1.2, "reference": "paper-fig2", "ref_gathered": 1.16,
        "ref_collisions": 0.3, "best": {"gathered": 0.6, "collisions": 0.9}, "samples": 16,
        "age": 5.0, "advice": "It bumps 1.20 times a minute (paper-fig2 0.30): turn away "
        "sooner, as an obstacle bar first shows.",
    }  # fmt: skip
    texts = _panel_texts(session)
    joined = "\n".join(texts)
    assert "live score (per minute, 16 worlds, 5 s ago)" in joined
    assert " 0.40       1.20" in joined and " 1.16       0.30" in joined
    assert "paper-fig2" in texts and "best so far" in texts
    # the advice, wrapped to the panel's width, after the scores
    advice = [t for t in texts if t.startswith("It bumps")]
    assert advice and all(len(t) <= ADVICE_WIDTH for t in advice)
    assert " ".join(texts[texts.index(advice[0]) :][:2]).endswith("bar first shows.")


def test_the_panel_says_who_drives_in_watch_mode():
    session = Recorder("watch")
    joined = "\n".join(_panel_texts(session))
    assert "the network drives" in joined and "nothing held" not in joined
    session.inner.takeover = True  # taking over: the line shows what the person asks again
    joined = "\n".join(_panel_texts(session))
    assert "the network drives" not in joined
    teach = Recorder("teach")
    assert "nothing held" in "\n".join(_panel_texts(teach))


def test_the_networks_path_has_its_own_colour():
    session = Recorder()
    for command in ["forward"] * 120:
        session.inner.step(command)
    renderer = Renderer(session.world, session.robot)
    image = rgb_array(renderer.frame(session))[:, :640]

    def count(colour):
        return int(np.all(image == colour, axis=-1).sum())

    assert count(PATH_COLOUR) > 20 and count(NETWORK_PATH) == 0
    session.path_drivers = np.arange(len(session.path)) >= 60
    image = rgb_array(renderer.frame(session))[:, :640]
    assert count(PATH_COLOUR) > 10 and count(NETWORK_PATH) > 10


def test_the_window_records_every_fourth_frame_to_a_video(tmp_path):
    from PIL import Image

    path = tmp_path / "drive.gif"
    session = make_session()
    stats = run(session, {FORWARD}, seconds=0.5, video=VideoWriter(path, fps=15))
    assert stats["frames"] == 30
    assert stats["video_frames"] == -(-30 // VIDEO_EVERY) == 8
    with Image.open(path) as gif:
        assert gif.n_frames == 8 and gif.size == (1100, 700)


def test_drive_video_keys_and_view_options(tmp_path, capsys):
    video = tmp_path / "drive.gif"
    argv = ["drive", "--max-seconds", "0.1", "--no-record", "--video", str(video)]
    code, out, err = _main([*argv, "--keys", "plain", "--view", "map"], capsys)
    assert code == 0, err
    assert video.exists() and f"video: {video}" in out
    before = video.read_bytes()
    code, _, err = _main(argv, capsys)
    assert code == 2 and "already exists" in err and len(err.strip().splitlines()) == 1
    assert video.read_bytes() == before
    code, _, err = _main([*argv, "--force"], capsys)
    assert code == 0, err
    code, _, err = _main(["drive", "--no-record", "--keys", "analog"], capsys)
    assert code == 2 and err.startswith("error: --keys")
    code, _, err = _main(["drive", "--no-record", "--view", "top"], capsys)
    assert code == 2 and err.startswith("error: --view")
    code, _, err = _main(["drive", "--no-record", "--video", str(tmp_path / "a.avi")], capsys)
    assert code == 2 and "unknown video format" in err


class _PlainOnly(_WithoutRounds):
    """A session whose advance takes commands only."""

    takes_graded = False

    def advance(self, real_seconds: float, command: str | None, takeover: bool = False) -> int:
        return self._session.advance(real_seconds, command, takeover)


def test_a_session_taking_only_commands_gets_plain_keys(tmp_path):
    session = _PlainOnly(make_session())  # advance(real_seconds, command, takeover)
    renderer = Renderer(session.world, session.robot)
    js = GRADED.joystick
    x0 = session.sim.pose[0, 0]
    run(session, {FORWARD}, seconds=0.3, bindings=GRADED, renderer=renderer,
        joystick=FakeStick({js.forward_axis: 1.0}))  # fmt: skip
    assert session.sim.pose[0, 0] > x0 + 0.05  # the plain forward command, not the stick
    assert renderer.drive.scheme == "plain" and "plain commands only" in renderer.message


def test_quitting_a_least_squares_lesson_names_both_ways_to_re_learn_it(tmp_path):
    from huntgather.cli.live import _save_on_quit

    def lesson(name: str, options: dict | None = None, **settings) -> list[str]:
        net = Network("linear", list(INPUTS), [[0.0] * 4] * 2, [0.0, 0.0])
        record = tmp_path / f"{name}.jsonl"
        session = LiveSession(
            load_world(WORLD),
            load_robot(),
            net,
            record=record,
            options=options or {},
            **{**WINDOW_LESSON, **settings},
        )
        for _ in range(60):  # longer than the reaction delay
            session.step(np.array([0.5, 0.5]))
        session.close()
        assert session.samples
        lines = _save_on_quit(session)
        assert lines[0].startswith("controller: ") and Path(lines[0].split(": ")[1]).exists()
        assert f"re-learn it: huntgather replay {record} --passes 5" in lines
        return lines

    hint = "or keep your rests at a ball: huntgather replay {} --keep-rests"
    assert hint.format(tmp_path / "plain.jsonl") in lesson("plain")
    # taught with the option, or by an online rule, there is nothing more to suggest
    assert not any("--keep-rests" in line for line in lesson("kept", {"keep_rests": True}))
    online = lesson("online", rule="widrow-hoff", eta=0.01, obstacle_weight=0.0)
    assert not any("--keep-rests" in line for line in online)
