"""Lessons through the robot link: the teaching study's people teach `robot --teach`'s session.

`huntgather robot --teach` teaches a `RobotSession`: control ticks at the robot's rate (8 a
second), no map and no rounds (a key cannot put a real robot down somewhere else), and, unless
told otherwise, graded input, the rule that fits the controller's units and the window's
reaction delay counted in ticks. Here the simulated robot board (`SimulatedIO`) stands for the
robot, and the frozen scripted people (`devices.PEOPLE`) teach through that session as they teach
in the window: each frame (60 a second) they look at the room, which they see as a person beside
a real robot sees it, and hold keys or the stick; `DriveInput` turns that into the drive.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from huntgather.bridge.io import SimulatedIO
from huntgather.evaluate.evaluation import random_world
from huntgather.experiments.devices import PEOPLE, GamepadPerson, GradedKeysPerson, keyboard_of
from huntgather.experiments.people import FRAME, Person
from huntgather.experiments.seat import SchemeState, view_of
from huntgather.live.controls import default_bindings
from huntgather.live.graded import DriveInput
from huntgather.live.robot_session import RobotSession
from huntgather.sim.network import Network
from huntgather.sim.presets import INPUTS
from huntgather.sim.robot import load_robot
from huntgather.sim.simulator import Simulator
from huntgather.sim.world import World
from huntgather.teach.defaults import ROBOT_RATE_HZ, WINDOW_LESSON, obstacle_weight_for
from huntgather.teach.rules import RULE_DEFAULTS, rule_for_units

#: `robot --teach`'s lesson for linear units when no option is given: the rule that fits them,
#: its η, the window's delay, the robot's control rate.
ROBOT_LESSON: dict[str, Any] = {
    "rule": rule_for_units("linear"),
    "eta": RULE_DEFAULTS[rule_for_units("linear")]["eta"],
    "delay": WINDOW_LESSON["delay"],
    "obstacle_weight": obstacle_weight_for(rule_for_units("linear")),
    "rate_hz": ROBOT_RATE_HZ,
}
#: What `robot --teach` did before it took graded input: Widrow-Hoff at the paper's η, no delay.
ROBOT_LESSON_BEFORE: dict[str, Any] = {
    **ROBOT_LESSON, "rule": "widrow-hoff", "eta": RULE_DEFAULTS["widrow-hoff"]["eta"], "delay": 0.0,
    "obstacle_weight": 0.0,
}  # fmt: skip


class BoardRoom:
    """What a person beside the simulated robot sees: the simulator, and the latest readings."""

    def __init__(self, io: SimulatedIO, session: RobotSession) -> None:
        self._sim, self._session = io.sim, session

    @property
    def sim(self) -> Simulator:
        """The simulator the board runs."""
        return self._sim

    @property
    def readings(self) -> np.ndarray:
        """The readings of the last frame the session took (what its panel shows)."""
        return self._session.readings


def new_bridge_session(
    seed: int, lesson: dict[str, Any], record: str | os.PathLike[str] | None = None
) -> tuple[SimulatedIO, RobotSession]:
    """The simulated board and `robot --teach`'s session on it, for a lesson laid out by seed.

    The room is a random 4 m arena of the teaching study (gathered balls come back elsewhere,
    as in the window), and the network starts from zero weights.
    """
    robot = load_robot()
    world = random_world(6, 4)
    world = World(world.config.model_copy(update={"on_gather": "replace"}), world.source)
    io = SimulatedIO(world, robot, seed)
    blank = Network("linear", INPUTS, np.zeros((2, 4)), [0.0, 0.0], name=f"robot-taught-{seed}")
    session = RobotSession(
        io,
        robot,
        blank,
        lesson["rule"],
        lesson["eta"],
        rate_hz=lesson["rate_hz"],
        delay=lesson["delay"],
        obstacle_weight=lesson["obstacle_weight"],
        seed=seed,
        record=record,
    )
    return io, session


def bridge_person(kind: str, seed: int, io: SimulatedIO, drive: DriveInput) -> Person:
    """Person `kind` of seed, beside the board's robot, reading `drive`'s graded keys."""
    person = PEOPLE[kind](seed)
    if isinstance(person, GradedKeysPerson):
        person.scheme = SchemeState(drive)
    person.reset(io.world.config)
    return person


def drive_bridge_lesson(
    io: SimulatedIO, session: RobotSession, kind: str, seed: int, seconds: float
) -> None:
    """Run a lesson through the session headless, frame by frame, as `run_window` would.

    Each frame (`people.FRAME` seconds): the person looks and holds, the drive input turns that
    into the drive, the session runs the control ticks that fall due.
    """
    drive = DriveInput(default_bindings(), keyboard_of(kind))
    person = bridge_person(kind, seed, io, drive)
    room, dt = BoardRoom(io, session), FRAME
    elapsed = 0.0
    while elapsed < seconds - 1e-9:
        out = person.frame(view_of(room))
        stick = isinstance(person, GamepadPerson)
        keys: frozenset[str] = frozenset() if stick else frozenset(out)
        axes = (float(out[0]), float(out[1])) if stick else None
        command = drive.update(keys, dt, axes)
        elapsed += session.advance(min(dt, seconds - elapsed), command) * session.dt


def bridge_lesson(kind: str, seed: int, seconds: float, lesson: dict[str, Any]) -> dict[str, Any]:
    """One lesson of `seconds` simulated seconds by person `kind` through a RobotSession.

    Nothing is recorded. Returns the taught network (as "final" and "best": the session keeps
    no best), its samples and how the person drove while teaching (gathered and collisions a
    minute).
    """
    io, session = new_bridge_session(seed, lesson)
    drive_bridge_lesson(io, session, kind, seed, seconds)
    session.close()
    minutes = io.clock() / 60.0
    return {
        "final": session.network,
        "best": session.network,
        "samples": session.samples,
        "person": {
            "gathered": float(io.sim.gathered[0]) / minutes,
            "collisions": float(io.sim.collisions[0]) / minutes,
        },
    }


__all__ = [
    "ROBOT_LESSON",
    "ROBOT_LESSON_BEFORE",
    "BoardRoom",
    "bridge_lesson",
    "bridge_person",
    "drive_bridge_lesson",
    "new_bridge_session",
]
