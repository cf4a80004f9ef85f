"""The teaching study's window lessons: a scripted person drives a window session headless.

A lesson runs frame by frame as `live.window.run_window` would: each frame the person looks at
the view and holds keys or the stick (`seat.Seat`), the window's own input code
(`live.graded.DriveInput`) turns that into the session's drive, and the session advances one
frame of the window's fixed-step clock. The live score runs on simulated time, every
`Settings.score_every` seconds, as the window runs it by wall time.

A lesson that demonstrates and then corrects is the same lesson as the one that only
demonstrates, up to the moment the person turns the window to watch mode: `lesson_and_correcting`
runs that common start once and goes on from a copy of everything there (session, person,
input, score), which gives both lessons exactly as if each had been run alone.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from huntgather.evaluate.evaluation import random_world
from huntgather.experiments.devices import keyboard_of
from huntgather.experiments.people import FRAME
from huntgather.experiments.seat import Seat
from huntgather.live.controls import default_bindings
from huntgather.live.graded import DriveInput
from huntgather.live.score import LiveScore
from huntgather.live.session import LiveSession
from huntgather.sim.network import Network
from huntgather.sim.presets import INPUTS, load_controller
from huntgather.sim.robot import load_robot
from huntgather.teach.defaults import WINDOW_LESSON
from huntgather.teach.online import Learning

__all__ = [
    "Driving",
    "counted_alike",
    "drive_lesson",
    "lesson_and_correcting",
    "new_session",
    "rests_kept",
    "window_lesson",
]


class LessonSettings(Protocol):
    """What a lesson takes from the study's settings (`teaching.Settings`)."""

    @property
    def seconds(self) -> float:
        """Simulated seconds of a lesson."""
        ...

    @property
    def score_every(self) -> float:
        """Simulated seconds between live scores."""
        ...

    @property
    def score_arenas(self) -> int:
        """Arenas of each live score."""
        ...


def new_session(seed: int, lesson: dict[str, Any] | None = None, **kw: Any) -> LiveSession:
    """A window session in a random 4 m teaching arena laid out by seed, from zero weights."""
    settings = {**WINDOW_LESSON, **(lesson or {})}
    blank = Network("linear", INPUTS, np.zeros((2, 4)), [0.0, 0.0], name=f"taught-{seed}")
    return LiveSession(random_world(6, 4), load_robot(), blank, seed=seed, **settings, **kw)


@dataclass
class Driving:
    """A person at a window session, and how far into the lesson they are.

    Attributes:
        session: the window session taught.
        drive: the window's input code, turning held keys or the stick into the drive.
        seat: the person, who looks each frame and holds what they decide.
        elapsed: simulated seconds driven so far.
    """

    session: LiveSession
    drive: DriveInput
    seat: Seat
    elapsed: float = 0.0

    @classmethod
    def start(
        cls, session: LiveSession, kind: str, seed: int, correct_after: float | None = None
    ) -> Driving:
        """Person `kind` of seed sits down at session (see `Seat` for correct_after)."""
        drive = DriveInput(default_bindings(), keyboard_of(kind))
        return cls(session, drive, Seat(kind, seed, session, drive, correct_after))

    def run(
        self,
        seconds: float,
        on_frame: Callable[[LiveSession], None] | None = None,
        until: float | None = None,
    ) -> None:
        """Drive frame by frame until `seconds` simulated seconds into the lesson.

        Each frame, under a clock that ticks FRAME seconds a frame: look, hold, drive input,
        advance. With until, stop sooner, before the first frame that starts at or after
        `until` simulated seconds of the session's time.
        """
        session, seat, dt = self.session, self.seat, FRAME
        while self.elapsed < seconds - 1e-9:
            if until is not None and session.time >= until - 1e-9:
                return
            seat.look()
            command = self.drive.update(seat.keys, dt, seat.axes)
            # the window cuts its last frame to the time left, as here
            step = min(dt, seconds - self.elapsed)
            self.elapsed += session.advance(step, command, seat.takeover) * session.sim.dt
            if on_frame is not None:
                on_frame(session)


def drive_lesson(
    session: LiveSession,
    kind: str,
    seed: int,
    seconds: float,
    on_frame: Callable[[LiveSession], None] | None = None,
    correct_after: float | None = None,
) -> None:
    """Run a lesson headless, frame by frame, as `live.window.run_window` would.

    With correct_after, the person demonstrates for that many simulated seconds, then turns
    the window to watch mode and takes over where the network goes wrong (`Person.take_over`).
    """
    Driving.start(session, kind, seed, correct_after).run(seconds, on_frame)


class StudyScore:
    """The window's live score on simulated time: a score every `every` simulated seconds.

    Called after every frame; scores the session's network, waiting for the result, each time
    the session's time passes the next mark.
    """

    def __init__(self, s: LessonSettings) -> None:
        self.live = LiveScore(
            load_robot(), load_controller("paper-fig2"), arenas=s.score_arenas, every=s.score_every
        )
        self.every, self.next = s.score_every, s.score_every

    def __call__(self, session: LiveSession) -> None:
        if session.time >= self.next:
            self.next += self.every
            self.live._started = -float("inf")  # by simulated time, not the wall clock
            self.live.offer(session.network, session.samples)
            self.live.wait()

    def fork(self) -> StudyScore:
        """A copy that goes on from here on its own."""
        other = copy.copy(self)
        other.live = self.live.fork()
        return other


def _result(driving: Driving, score: StudyScore, alike: bool) -> dict[str, Any]:
    """What a lesson gives: the final and best-kept networks, and how the person drove."""
    session = driving.session
    session.close()
    minutes = session.time / 60.0
    return {
        "final": session.network,
        "best": score.live.best_network or session.network,
        "alike": counted_alike(session.learning) if alike else None,
        # (a least-squares option: the window's lessons have it, the paper's do not)
        "rests": rests_kept(session.learning) if session.rule == "least-squares" else None,
        "samples": session.samples,
        # how the person drove while teaching, for the table
        "person": {
            "gathered": session.gathered / minutes,
            "collisions": session.collisions / minutes,
        },
    }


def window_lesson(
    kind: str,
    seed: int,
    s: LessonSettings,
    lesson: dict[str, Any] | None = None,
    correct_after: float | None = None,
) -> dict[str, Any]:
    """One lesson of s.seconds by person `kind` of seed, with the window's defaults and lesson.

    Returns the final network, the best the live score kept, the samples re-learned counting
    alike (`counted_alike`; None for a lesson that corrects) and keeping the person's rests at
    a ball (`rests_kept`; None for a lesson not taught by least squares), the number of
    samples and how the person drove while teaching (gathered and collisions a minute).
    """
    score = StudyScore(s)
    driving = Driving.start(new_session(seed, lesson, score=False), kind, seed, correct_after)
    driving.run(s.seconds, score)
    return _result(driving, score, alike=correct_after is None)


def lesson_and_correcting(
    kind: str, seed: int, s: LessonSettings, correct_after: float
) -> tuple[dict[str, Any], dict[str, Any]]:
    """`window_lesson` of kind and seed, and the same with correct_after, sharing their start.

    Both lessons are the same until the person turns to watch mode at correct_after: that part
    runs once, and the correcting lesson goes on from a copy of everything at that frame.
    """
    score = StudyScore(s)
    driving = Driving.start(new_session(seed, None, score=False), kind, seed)
    driving.run(s.seconds, score, until=correct_after)
    correcting, correcting_score = copy.deepcopy(driving), score.fork()
    correcting.seat.correct_after = correct_after
    driving.run(s.seconds, score)
    correcting.run(s.seconds, correcting_score)
    return _result(driving, score, alike=True), _result(correcting, correcting_score, alike=False)


def counted_alike(learning: Learning) -> Network:
    """The network the lesson gives with every sample counting the same (obstacle_weight 0).

    While the person demonstrates, the robot moves as they drive, whatever the weights, so the
    same samples re-learned unweighted are exactly that lesson's final weights.
    """
    if not learning.settings.obstacle_weight:  # already so: nothing to learn again
        return learning.network
    net = learning.relearned(obstacle_weight=0.0)
    net.name = f"{learning.template.name}-alike"
    return net


def rests_kept(learning: Learning) -> Network:
    """The network the lesson's samples give keeping the person's rests at a ball (keep_rests).

    For a lesson the person drove throughout, exactly that lesson with keep_rests, for the
    reason `counted_alike` gives. For a lesson that corrects, where the network drove between
    the take-overs, it is what ``replay --keep-rests`` of its recording gives: the same samples
    re-learned, not the lesson the option would have taught live.
    """
    if learning.settings.keep_rests:
        return learning.network
    net = learning.relearned(keep_rests=True)
    net.name = f"{learning.template.name}-rests"
    return net
