"""The teaching study: its lessons run headless exactly as through the real window loop."""

from __future__ import annotations

import json

import numpy as np
import pytest

from huntgather.experiments import bridge_lessons, teaching, window_lessons
from huntgather.experiments.families import FAMILIES, rates, rates_of, world_of
from huntgather.experiments.people import FPS
from huntgather.experiments.seat import SchemeState, Seat, view_of
from huntgather.live.controls import default_bindings
from huntgather.live.graded import DriveInput
from huntgather.live.window import run_window
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import load_robot
from huntgather.teach.recording import load_recording
from huntgather.teach.replay import replay


class FrameClock:
    """A clock whose every tick is one frame of the window's fixed step."""

    def tick(self, fps: int) -> float:
        return 1000.0 / FPS


class Stick:
    """A gamepad whose axes are what the scripted person holds this frame."""

    def __init__(self, seat: Seat) -> None:
        self.seat = seat
        js = default_bindings().joystick
        self.axis = {js.turn_axis: 0, js.forward_axis: 1}

    def get_name(self) -> str:
        return "scripted thumb"

    def get_numaxes(self) -> int:
        return 2

    def get_axis(self, i: int) -> float:
        axes = self.seat.axes or (0.0, 0.0)
        return axes[self.axis[i]]

    def get_numbuttons(self) -> int:
        return 1

    def get_button(self, i: int) -> bool:
        return self.seat.takeover  # button 0 is the take-over button


def _window_lesson(monkeypatch, session, on_made, seconds: float, **kw) -> None:
    """Run session through the real window loop under the frame clock for seconds.

    The window builds its own DriveInput; on_made gets it, so that the person can read that
    one's state.
    """
    from huntgather.live import window as window_module

    made, real = [], window_module.DriveInput

    def spy(*args, **kwargs):
        made.append(real(*args, **kwargs))
        on_made(made[-1])
        return made[-1]

    monkeypatch.setattr(window_module, "DriveInput", spy)
    run_window(session, default_bindings(), max_seconds=seconds, clock=FrameClock(), **kw)
    assert len(made) == 1


def _samples(path) -> list[str]:
    lines = path.read_text().splitlines()
    header = json.loads(lines[0])
    header.pop("created")
    return [json.dumps(header), *lines[1:]]


@pytest.mark.parametrize(
    ("kind", "correct_after"),
    [
        ("graded-keys", None),
        ("gamepad", None),
        ("plain-keys", None),
        ("graded-keys", 1.0),
        ("gamepad", 1.0),
    ],
)
def test_a_headless_lesson_records_what_the_window_loop_records(
    tmp_path, monkeypatch, kind, correct_after
):
    seconds, seed = 3.0, 4
    headless = window_lessons.new_session(seed, record=tmp_path / "headless.jsonl")
    window_lessons.drive_lesson(headless, kind, seed, seconds, correct_after=correct_after)
    headless.close()

    windowed = window_lessons.new_session(seed, record=tmp_path / "window.jsonl")
    keys = "plain" if kind == "plain-keys" else "graded"
    seat = Seat(kind, seed, windowed, DriveInput(default_bindings(), keys), correct_after)
    if kind == "graded-keys":  # the person reads the window's own graded keys
        seat.person.scheme = None

    def pressed() -> set[str]:
        seat.look()
        # at the keyboard, the take-over key is a shift held beside the drive keys
        shift = {"left shift"} if seat.takeover and kind != "gamepad" else set()
        return set(seat.keys) | shift

    stick = Stick(seat) if kind == "gamepad" else None
    renderer_keys = {"keys": keys}

    def on_frame(n, session, surface):
        return None

    def on_made(drive: DriveInput) -> None:  # the person reads the window's own graded keys
        if kind == "graded-keys":
            seat.person.scheme = SchemeState(drive)

    _window_lesson(
        monkeypatch, windowed, on_made, seconds,
        pressed=pressed, joystick=stick, on_frame=on_frame, **renderer_keys,
    )  # fmt: skip
    a, b = _samples(tmp_path / "headless.jsonl"), _samples(tmp_path / "window.jsonl")
    assert len(a) > 100 and a == b
    if correct_after is not None:  # it did turn to correcting, and took over
        assert windowed.mode == "watch"
        assert any(json.loads(line).get("tag") == "takeover" for line in b[1:])


@pytest.mark.parametrize("kind", ["graded-keys", "gamepad", "plain-keys"])
def test_a_headless_robot_link_lesson_records_what_the_window_loop_records(
    tmp_path, monkeypatch, kind
):
    """robot --teach's session over the simulated board: headless lesson = the window's."""
    seconds, seed, lesson = 4.0, 3, bridge_lessons.ROBOT_LESSON
    io, headless = bridge_lessons.new_bridge_session(seed, lesson, tmp_path / "headless.jsonl")
    bridge_lessons.drive_bridge_lesson(io, headless, kind, seed, seconds)
    headless.close()

    io, windowed = bridge_lessons.new_bridge_session(seed, lesson, tmp_path / "window.jsonl")
    room = bridge_lessons.BoardRoom(io, windowed)
    held: dict = {"axes": None}

    def on_made(drive: DriveInput) -> None:
        held["person"] = bridge_lessons.bridge_person(kind, seed, io, drive)

    def pressed() -> set[str]:
        out = held["person"].frame(view_of(room))
        if kind == "gamepad":
            held["axes"] = (float(out[0]), float(out[1]))
            return set()
        return set(out)

    class BoardStick(Stick):
        def get_axis(self, i: int) -> float:
            return (held["axes"] or (0.0, 0.0))[self.axis[i]]

        def get_button(self, i: int) -> bool:
            return False

    _window_lesson(
        monkeypatch, windowed, on_made, seconds,
        pressed=pressed, joystick=BoardStick(None) if kind == "gamepad" else None,
        keys="plain" if kind == "plain-keys" else "graded",
    )  # fmt: skip
    a, b = _samples(tmp_path / "headless.jsonl"), _samples(tmp_path / "window.jsonl")
    assert len(a) > 10 and a == b
    header = json.loads(a[0])
    assert header["rule"] == "least-squares" and header["notes"]["delay"] == 0.25
    if kind != "plain-keys":
        assert all(json.loads(line)["cmd"] == "graded" for line in a[1:] if '"cmd"' in line)


def test_the_study_reports_every_lesson_against_paper_fig2(tmp_path):
    s = teaching.Settings(
        people=("graded-keys",), lessons=1, seconds=4.0, worlds=3, paper_lessons=1,
        score_every=2.0, score_arenas=2, jobs=1, correct_lessons=1, correct_after=2.0,
        correcting_people=("gamepad",), robot_lessons=1, robot_people=("graded-keys",),
        coached_lessons=1, coached_people=("coached-gamepad",),
    )  # fmt: skip
    section = teaching.run(tmp_path, None, s)
    m = section.metrics
    keys = ["window/graded-keys", "paper/graded-keys", f"{teaching.CORRECTING}/gamepad"]
    keys += [f"{teaching.ROBOT}/graded-keys", f"{teaching.ROBOT_BEFORE}/plain-keys"]
    for key in keys:
        (entry,) = m[key]
        assert entry["samples"] > 0
        for which in ("final", "best"):
            assert set(FAMILIES) <= set(entry[which]) and len(entry[which]["weights"]) == 2
    assert "| window | graded-keys | 1 |" in section.body
    assert f"| {teaching.ROBOT} | graded-keys | 1 |" in section.body
    # the row of samples counted alike is exactly the same lesson taught at obstacle weight 0
    (alike,) = m[f"{teaching.ALIKE}/graded-keys"]
    assert "best" not in alike and f"| {teaching.ALIKE} | graded-keys | 1 |" in section.body
    unweighted = window_lessons.window_lesson("graded-keys", 1, s, {"obstacle_weight": 0.0})[
        "final"
    ]
    assert alike["final"]["weights"] == unweighted.weights.tolist()
    assert alike["final"]["bias"] == unweighted.bias.tolist()
    assert alike["final"]["weights"] != entry_weights(m, "window/graded-keys")
    # and the row keeping the rests at a ball is exactly the lesson taught with keep_rests
    (rests,) = m[f"{teaching.RESTS}/graded-keys"]
    assert "best" not in rests and f"| {teaching.RESTS} | graded-keys | 1 |" in section.body
    lesson = {"options": {"keep_rests": True}}
    kept = window_lessons.window_lesson("graded-keys", 1, s, lesson)["final"]
    assert rests["final"]["weights"] == kept.weights.tolist()
    assert rests["final"]["bias"] == kept.bias.tolist()
    # the correcting lesson's samples re-learned keeping the rests: what replay gives of its
    # recording with --keep-rests
    (corrected,) = m[f"{teaching.CORRECTING_RESTS}/gamepad"]
    assert f"| {teaching.CORRECTING_RESTS} | gamepad | 1 |" in section.body
    session = window_lessons.new_session(1, score=False, record=tmp_path / "corr.jsonl")
    window_lessons.drive_lesson(session, "gamepad", 1, s.seconds, correct_after=s.correct_after)
    session.close()
    replayed = replay(load_recording(tmp_path / "corr.jsonl"), changes={"keep_rests": True})
    assert corrected["final"]["weights"] == replayed.network.weights.tolist()
    assert corrected["final"]["bias"] == replayed.network.bias.tolist()
    # the coached person's lesson and its alike row
    assert entry_weights(m, f"{teaching.COACHED}/coached-gamepad")
    assert f"| {teaching.COACHED_ALIKE} | coached-gamepad | 1 |" in section.body
    assert f"| {teaching.COACHED_RESTS} | coached-gamepad | 1 |" in section.body


def test_a_coached_person_slows_for_a_ball_from_farther_and_is_otherwise_the_same():
    from huntgather.experiments.devices import PEOPLE

    plain, coached = PEOPLE["graded-keys"](4), PEOPLE["coached-graded-keys"](4)
    assert (plain.APPROACH, coached.APPROACH) == (0.35, 0.9)
    assert plain.side == coached.side  # the same seed draws the same person
    session = window_lessons.new_session(2, score=False)
    for person in (plain, coached):
        person.reset(session.world.config)
    # a ball 0.6 m ahead of the front, nothing else in view: the coached person is slower
    robot = session.robot
    reach = robot.config.body_offset + robot.config.body_radius
    pose = session.sim.pose[0]
    ahead = pose[:2] + (reach + 0.6) * np.array([np.cos(pose[2]), np.sin(pose[2])])
    view = {
        "pose": pose.copy(), "in_contact": False, "speed": 0.3,
        "balls": ahead[None], "ball_ids": np.array([0]), "ball_r": 0.04,
        "readings": np.array([0.0, 0.0, 0.4, 0.4]),
    }  # fmt: skip
    fwd = [person.intent(dict(view))[0] for person in (plain, coached)]
    assert fwd[0] == 1.0  # full speed until 0.45 m
    assert fwd[1] == pytest.approx((0.6 - 0.10) / 0.9)  # already slowing


def entry_weights(metrics, key):
    (entry,) = metrics[key]
    return entry["final"]["weights"]


def test_every_family_is_laid_out_and_paper_fig2_hunts_there():
    robot, net = load_robot(), load_controller("paper-fig2")
    for family in FAMILIES:
        r = rates(net, robot, family, range(100_000, 100_004), seconds=20.0)
        assert r.shape == (4, 2) and np.isfinite(r).all()
    with pytest.raises(ValueError, match="unknown family"):
        world_of("moon", 1)


@pytest.mark.parametrize("kind", ["graded-keys", "gamepad"])
def test_a_lesson_and_its_correcting_twin_run_together_are_each_as_run_alone(kind):
    s = teaching.Settings(seconds=4.0, score_every=1.0, score_arenas=2)
    both = window_lessons.lesson_and_correcting(kind, 3, s, correct_after=2.0)
    alone = (
        window_lessons.window_lesson(kind, 3, s),
        window_lessons.window_lesson(kind, 3, s, correct_after=2.0),
    )
    for together, by_itself in zip(both, alone, strict=True):
        assert (
            together["samples"] == by_itself["samples"]
            and together["person"] == by_itself["person"]
        )
        for which in ("final", "best"):
            assert np.array_equal(together[which].weights, by_itself[which].weights)
            assert np.array_equal(together[which].bias, by_itself[which].bias)
    assert both[1]["alike"] is None and both[0]["alike"] is not None
    # the twin did correct: it is not the demonstrating lesson
    assert not np.array_equal(both[0]["final"].weights, both[1]["final"].weights)


def test_networks_evaluated_together_score_as_each_alone():
    robot, seeds = load_robot(), range(100_000, 100_003)
    nets = [load_controller("paper-fig2"), load_controller("paper-fig4b")]
    for family in FAMILIES:
        together = rates_of(nets, robot, family, seeds, seconds=10.0)
        alone = [rates(net, robot, family, seeds, seconds=10.0) for net in nets]
        assert together.shape == (2, 3, 2)
        assert np.array_equal(together, np.array(alone), equal_nan=True)
