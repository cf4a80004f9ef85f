"""The live score: how well the weights being taught would hunt on their own, while teaching.

Every few seconds the current network is run on the same set of unseen random arenas with the
batched engine, in a background thread (the compiled episode loop releases the GIL, so the
window keeps drawing), beside a hand-wired reference controller on the very same arenas. The
arenas' seeds (`SEEDS`) are kept apart from the ones any study tests on, so a score seen while
teaching never leaks into a test. The best weights so far are kept, by `Score.merit`.

Each score also probes the wheels with a ball dead ahead (`evaluate.probes`), and `advice` turns
the score and the reference's into the one thing to teach next. A robot that drives on through
balls needs its teacher to slow down sooner: the teaching study's coached people, who slow from
as far as a ball shows, teach robots that gather 30-45 % more in its large arenas with the
window's defaults (two to three times as much with every sample counting the same). One that
bumps more than the reference needs earlier turns.
"""

from __future__ import annotations

import copy
import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from huntgather.evaluate.evaluation import evaluate_controller
from huntgather.evaluate.probes import DRIVES_ON, wheels_at_a_ball
from huntgather.sim.network import Network
from huntgather.sim.robot import Robot

__all__ = [
    "ARENAS",
    "AS_GOOD",
    "EVERY",
    "SECONDS",
    "SEEDS",
    "LiveScore",
    "Score",
    "advice",
    "reference_for",
]

#: Seeds of the live score's arenas: far from the test worlds of every study (which use seeds
#: below 200,000).
SEEDS = 900_000
#: Arenas per evaluation, simulated seconds in each, and wall seconds between evaluations.
ARENAS, SECONDS, EVERY = 32, 60.0, 5.0
#: Hand-wired controllers to compare with, by robot file name; any other robot gets paper-fig2.
REFERENCES = {"corgi": "corgi-handwired"}
#: As good as the reference: at least this share of its gathering, and at most its collisions
#: plus this many a minute.
AS_GOOD = (0.9, 0.05)


@dataclass(frozen=True)
class Score:
    """One evaluation: rates per simulated minute, averaged over the arenas."""

    gathered: float
    collisions: float
    samples: int
    at: float  # time.monotonic() when it finished
    #: The faster wheel's command with a ball dead ahead (`probes.wheels_at_a_ball`).
    at_a_ball: float = math.nan

    @property
    def merit(self) -> float:
        """What the best weights are chosen by: gathered minus collisions, per minute."""
        return self.gathered - self.collisions


def reference_for(robot_name: str | None) -> str:
    """The hand-wired preset the live score compares with for a robot."""
    return REFERENCES.get(robot_name or "", "paper-fig2")


def advice(
    current: Score, reference: Score, name: str = "the reference", suggest_keep_rests: bool = False
) -> str:
    """The one thing to teach next, judged against the reference on the same arenas.

    In this order: a robot that gathers too little and drives on through balls; one that bumps
    more than the reference; one that gathers too little; else it is as good (`AS_GOOD`).
    With suggest_keep_rests (for a least-squares lesson that does not keep the person's rests at
    a ball) the first also names the option that makes a robot stop where the person stopped.
    """
    share, slack = AS_GOOD
    few = current.gathered < share * reference.gathered
    if few and current.at_a_ball > DRIVES_ON:
        return (
            f"It rolls on through balls (wheels at {current.at_a_ball:.2f} of full speed with "
            "a ball just ahead): slow down sooner as you near a ball, and stop on it"
            + ("; or teach with --keep-rests." if suggest_keep_rests else ".")
        )
    if current.collisions > reference.collisions + slack:
        return (
            f"It bumps {current.collisions:.2f} times a minute ({name} "
            f"{reference.collisions:.2f}): turn away sooner, as an obstacle bar first shows."
        )
    if few:
        return (
            f"It gathers {current.gathered:.2f} a minute ({name} {reference.gathered:.2f}): "
            "show it more balls, from new places (new rounds)."
        )
    return f"As good as {name} on these arenas: save it."


def _at_a_ball(net: Network, robot: Robot) -> float:
    return float(np.abs(wheels_at_a_ball(net, robot)).max())


def _rates(net: Network, robot: Robot, arenas: int, seconds: float) -> tuple[float, float]:
    ev = evaluate_controller(net, robot, arenas, seconds, seed=SEEDS)
    return ev.aggregates["gathered_per_minute"].mean, ev.aggregates["collisions_per_minute"].mean


class LiveScore:
    """Scores networks in a background thread, at most one evaluation at a time.

    Call `offer` as often as you like (every frame): it starts an evaluation of the network
    when none is running and `every` seconds have passed since the last one started. `current`,
    `reference` and `best` are read by the window; they change only by whole assignments.

    Args:
        robot: the robot the networks drive.
        reference: the hand-wired network to compare with (scored once, first).
        arenas, seconds, every: as `ARENAS`, `SECONDS`, `EVERY`.
        clock: wall time in seconds (tests pass a fake one).
        rates: how a network is scored, returning (gathered, collisions) per minute; default
            the batched engine on the score's arenas.
    """

    def __init__(
        self,
        robot: Robot,
        reference: Network,
        arenas: int = ARENAS,
        seconds: float = SECONDS,
        every: float = EVERY,
        clock: Callable[[], float] = time.monotonic,
        rates: Callable[[Network], tuple[float, float]] | None = None,
    ) -> None:
        self.robot, self.reference_network = robot, reference
        self.arenas, self.seconds, self.every, self.clock = arenas, seconds, every, clock
        self._rates = rates or (lambda net: _rates(net, robot, arenas, seconds))
        self.reference: Score | None = None
        self.current: Score | None = None
        self.best: Score | None = None
        self.best_network: Network | None = None
        self.error: str | None = None
        self._thread: threading.Thread | None = None
        self._started = -float("inf")

    @property
    def busy(self) -> bool:
        """Whether an evaluation is running."""
        return self._thread is not None and self._thread.is_alive()

    def offer(self, network: Network, samples: int) -> bool:
        """Start scoring network (taught on `samples` samples) if it is time.

        Returns whether an evaluation started.
        """
        now = self.clock()
        if self.busy or self.error or now - self._started < self.every or samples == 0:
            return False
        self._started = now
        self._thread = threading.Thread(
            target=self._run, args=(network.copy(), samples), daemon=True, name="live-score"
        )
        self._thread.start()
        return True

    def _run(self, network: Network, samples: int) -> None:
        try:
            if self.reference is None:
                g, c = self._rates(self.reference_network)
                ball = _at_a_ball(self.reference_network, self.robot)
                self.reference = Score(g, c, 0, self.clock(), ball)
            g, c = self._rates(network)
            ball = _at_a_ball(network, self.robot)
        except Exception as exc:  # shown in the window; the lesson goes on without a score
            self.error = f"live score stopped: {type(exc).__name__}: {exc}"
            return
        score = Score(g, c, samples, self.clock(), ball)
        self.current = score
        if self.best is None or score.merit > self.best.merit:
            self.best, self.best_network = score, network

    def wait(self, timeout: float | None = None) -> None:
        """Wait for a running evaluation to finish (tests, and before saving the best)."""
        if self._thread is not None:
            self._thread.join(timeout)

    def fork(self) -> LiveScore:
        """A copy with the same scores and best weights that goes on on its own.

        Waits for a running evaluation first, so that both start from its result.
        """
        self.wait()
        other = copy.copy(self)
        other._thread = None
        return other

    def forget(self) -> None:
        """Drop the current and best scores; the reference stays.

        The weights they scored were undone or replaced.
        """
        self.wait()
        self.current = self.best = None
        self.best_network = None
