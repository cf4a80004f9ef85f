"""The state behind the live teaching window: what it shows and what its controls change.

No drawing happens here (and no pygame): the window reads these attributes every frame and
calls :meth:`LiveSession.advance` with the command of the keys held and the real time passed.
What it shares with the real robot's session (the modes, the learning and its recording,
starting again) is `huntgather.live.mode_switch.ModeSwitch`.

What drives: a command name ("forward", "left", ...), or graded wheel targets (one number in
[-1, 1] per motor: the gamepad's stick, or the keyboard's graded scheme), or nothing.

Modes:
    teach: the person's command drives the robot and teaches the network online. With no
        drive key held the robot is held still and nothing is learned: idle time teaches
        nothing (a person who presses nothing is not showing "stand still"; press stop,
        Space by default, to teach that).
    watch: the network drives and nothing is learned; while take-over is held with a drive
        key, the person's command drives and teaches instead (HG-DAgger), recorded with the
        tag "takeover".
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from huntgather.config import dump_controller_config
from huntgather.config.limits import check
from huntgather.live.mode_switch import MAX_CATCH_UP, TAKEOVER_TAG, ModeSwitch
from huntgather.live.score import LiveScore, advice, reference_for
from huntgather.sim.network import Network
from huntgather.sim.presets import load_controller as _load_network
from huntgather.sim.robot import DT, Robot
from huntgather.sim.runner import fusable
from huntgather.sim.world import World
from huntgather.teach.lesson import Lesson

__all__ = [
    "SPEEDS",
    "LiveSession",
]

F64 = NDArray[np.float64]
SPEEDS = (0.25, 1.0, 4.0)


class LiveSession(ModeSwitch):
    """A live teaching session: a :class:`Lesson` plus mode, pause, speed and take-over."""

    #: The window may drive it with graded wheel targets as well as commands.
    takes_graded = True

    def __init__(
        self,
        world: World,
        robot: Robot,
        network: Network,
        rule: str,
        eta: float,
        seed: int = 0,
        init: str = "network",
        record: str | os.PathLike[str] | None = None,
        mode: str = "teach",
        rounds: float | None = None,
        score: LiveScore | bool = False,
        delay: float = 0.0,
        learn_hz: float | None = None,
        obstacle_weight: float = 0.0,
        options: Mapping[str, Any] | None = None,
    ) -> None:
        record_to = self._begin(mode, record)
        self.delay, self.learn_hz, self.obstacle_weight = delay, learn_hz, obstacle_weight
        self.options = dict(options or {})
        self._world, self.robot, self.rule, self.eta, self.seed = world, robot, rule, eta, seed
        self.learning: Lesson = self._new_learning(network, record_to, init)
        if rounds is not None:
            check("seconds", rounds, "rounds")
        self.rounds = rounds
        if score is True and not fusable([], robot):
            # Noisy sensors need the stepwise engine: one score would take some 25 s of Python
            # holding the window's thread, so such a robot is taught without a live score.
            score = False
        if score is True:
            reference = _load_network(reference_for(robot.config.name))
            score = LiveScore(robot, reference)
        self.live_score: LiveScore | None = score or None
        self._carry = 0.0
        self._path = np.zeros((0, 3))
        self._drivers: list[bool] = [False]

    # ------------------------------------------------------------------ what is shown
    @property
    def world(self) -> World:
        """The concrete world taught in (random objects placed from the seed)."""
        return self.lesson.world

    @property
    def sim(self):
        """The simulator (engine.Simulator) of the current lesson."""
        return self.lesson.sim

    @property
    def lesson(self) -> Lesson:
        """The current lesson (the Learning, driven by the simulator)."""
        return self.learning

    @property
    def readings(self) -> F64:
        """Robot 0's current sensor readings, (sensors,)."""
        return self.lesson.sim.readings[0]

    @property
    def outputs(self) -> F64:
        """The unit outputs of the last step, (units,)."""
        return np.asarray(self.lesson.outputs, dtype=float)

    @property
    def gathered(self) -> int:
        """Targets gathered since the (last) start."""
        return int(self.lesson.sim.gathered[0])

    @property
    def collisions(self) -> int:
        """Collisions since the (last) start."""
        return int(self.lesson.sim.collisions[0])

    @property
    def time(self) -> float:
        """Simulated seconds since the (last) start."""
        return self.lesson.sim.time

    @property
    def round(self) -> int:
        """The round being taught: 0 at the start, one more at every `new_round`."""
        return self.lesson.round

    @property
    def could_keep_rests(self) -> bool:
        """Whether re-learning this lesson with keep_rests would change it.

        A least-squares lesson taught without the option, by a robot with a target sensor that
        reads distance (the option needs one).
        """
        return (
            self.rule == "least-squares"
            and not self.options.get("keep_rests")
            and bool(self.lesson.targets)
        )

    @property
    def network_outputs(self) -> F64:
        """What the network itself outputs for the current readings, (units,).

        Its V, beside the teacher's targets zeta while teaching.
        """
        lesson = self.lesson
        x = self.readings[lesson.index]
        inputs = np.concatenate([x, lesson.previous]) if lesson.template.recurrent else x
        return lesson.unit_outputs(inputs)

    @property
    def path_drivers(self) -> list[bool]:
        """For every pose of `path`, whether the network drove the step that ended there."""
        return self._drivers

    @property
    def driver(self) -> str:
        """Who drove the last step: "network" or "person"."""
        return "network" if self._drivers[-1] else "person"

    @property
    def score(self) -> dict | None:
        """The live score as the window's panel reads it; None without a score.

        The current weights' gathered and collisions per minute, the reference's (ref_*) on the same
        unseen arenas, the best kept, the arenas scored on (samples) and how long ago (age), and
        the one thing to teach next (advice, `score.advice`).
        """
        live = self.live_score
        if live is None:
            return None
        out: dict = {
            "reference": reference_for(self.robot.config.name),
            "busy": live.busy,
            "samples": live.arenas,  # the panel shows it as the worlds scored on
        }
        if live.error:
            out["error"] = live.error
        if live.current is not None:
            out["gathered"], out["collisions"] = live.current.gathered, live.current.collisions
            out["taught_on"] = live.current.samples
            out["age"] = max(0.0, live.clock() - live.current.at)
        if live.reference is not None:
            out["ref_gathered"] = live.reference.gathered
            out["ref_collisions"] = live.reference.collisions
            if live.current is not None:
                out["advice"] = advice(
                    live.current, live.reference, out["reference"], self.could_keep_rests
                )
        if live.best is not None:
            best = live.best
            out["best"] = {
                "gathered": best.gathered, "collisions": best.collisions, "taught_on": best.samples,
            }  # fmt: skip
        return out

    @property
    def path(self) -> F64:
        """The axle pose at every step so far, (steps + 1, 3) (extended incrementally)."""
        poses = self.lesson.path
        if len(self._path) < len(poses):
            self._path = np.concatenate([self._path, np.array(poses[len(self._path) :])])
        return self._path

    # ------------------------------------------------------------------ stepping
    def step(self, command: str | NDArray[np.float64] | None, takeover: bool = False) -> bool:
        """One 10 ms step with what the person gives; returns whether it learned.

        The person gives a command name, graded wheel targets (one per motor, in [-1, 1]) or None.
        """
        self.takeover = bool(takeover)
        if self.paused:
            return False
        lesson = self.lesson
        if self.rounds is not None and lesson.sim.step_index:
            every = max(1, round(self.rounds / DT))
            if lesson.sim.step_index % every == 0:
                self.new_round()
        n = len(lesson)
        network_drove = False
        if self.mode == "teach":
            if command is None:
                self._hold_still()
            else:
                lesson.step(command)
        elif self.takeover and command is not None:
            lesson.step(command, TAKEOVER_TAG)
        else:
            command = None
            network_drove = True
            lesson.step(None)
        self._drivers.append(network_drove)
        if command is None or isinstance(command, str):
            self.command, self.wheels = command, None
        else:
            wheels = np.minimum(np.maximum(np.asarray(command, float), -1.0), 1.0)  # clipped
            self.command, self.wheels = "graded", wheels
        learned = len(lesson) > n
        if learned:
            self._note_error()
        return learned

    def _hold_still(self) -> None:
        """A step with the motors off and no sample: idle time teaches nothing."""
        self.lesson.hold_still()

    def advance(
        self, real_seconds: float, command: str | F64 | None, takeover: bool = False
    ) -> int:
        """Run the steps that real_seconds at the current speed make; returns steps run.

        The fraction of a step left over is carried to the next call; at most
        MAX_CATCH_UP simulated seconds run per call. Paused: nothing runs.
        """
        self.takeover = bool(takeover)
        if self.paused:
            return 0
        if not math.isfinite(real_seconds) or real_seconds < 0:
            raise ValueError(f"real_seconds must be a finite number >= 0, got {real_seconds}")
        due = self._carry + real_seconds * self.speed / DT
        limit = round(MAX_CATCH_UP / DT)
        steps = int(due + 1e-9)
        if steps >= limit:
            steps, self._carry = limit, 0.0
        else:
            self._carry = max(due - steps, 0.0)
        for _ in range(steps):
            self.step(command, takeover)
        if self.live_score is not None and steps:
            self.live_score.offer(self.network, self.samples)
        return steps

    def new_round(self) -> None:
        """Put the robot down somewhere else and scatter the balls: a new round of the lesson.

        Rounds show the robot many places and many approaches.
        """
        self.lesson.new_round()

    def undo(self, seconds: float = 3.0) -> int:
        """Withdraw the last `seconds` of demonstration and put the weights back to before them.

        The recording keeps them, marked withdrawn. Returns the samples withdrawn.
        """
        dropped = self.lesson.undo(seconds)
        for _ in range(min(dropped, len(self.errors))):
            self.errors.pop()
        return dropped

    def save_best(self, path: str | os.PathLike[str]) -> Path | None:
        """Write the best weights the live score has seen as a controller file.

        None when nothing has been scored yet.
        """
        live = self.live_score
        if live is None or live.best_network is None:
            return None
        target = Path(path)
        dump_controller_config(live.best_network.to_config(), target)
        return target

    # ------------------------------------------------------------------ controls
    def toggle_pause(self) -> bool:
        """Pause or resume; returns whether paused now."""
        self.paused = not self.paused
        self._carry = 0.0
        return self.paused

    def set_speed(self, speed: float) -> None:
        """Simulation speed: 0.25, 1 or 4 times real time."""
        if speed not in SPEEDS:
            raise ValueError(f"speed must be one of 0.25, 1, 4, got {speed!r}")
        self.speed = float(speed)

    def _new_learning(self, network: Network, record: Path | None, init: str = "network") -> Lesson:
        """A lesson from the session's world and seed."""
        return Lesson(
            self._world,
            self.robot,
            network,
            self._settings(init, self.learn_hz),
            self.seed,
            record,
            notes=_NOTES,
        )

    def _started_again(self) -> None:
        self._carry = 0.0
        self._path = np.zeros((0, 3))
        self._drivers = [False]

    def load_controller(self, source: str | os.PathLike[str] | Network) -> None:
        """Replace the network by a preset or controller file and restart the lesson from it.

        Raises:
            ConfigError: the file or preset name is unusable.
            ValueError: the rule cannot train this network (e.g. widrow-hoff on threshold
                units); the session is then left as it was.
        """
        self._restart(_load_network(source))

    def close(self) -> None:
        """Finish the recording, if any, and the live score's evaluation."""
        self.lesson.close()
        if self.live_score is not None:
            self.live_score.wait()


_NOTES = {"driver": "live"}
