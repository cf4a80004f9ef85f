"""A scripted person at the window: what they read off the screen, and what they hold.

The teaching study's people (`devices.PEOPLE`) decide from a view: the robot's pose and speed,
the balls, the readings. `view_of` takes it from anything that shows a simulator and the
readings the session last took (the window's `LiveSession`, or the room around a simulated robot
board); `Seat` puts a person in front of a window session for a lesson, frame by frame.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from huntgather.experiments.devices import PEOPLE, GamepadPerson, GradedKeysPerson
from huntgather.experiments.people import Person
from huntgather.live.graded import DriveInput
from huntgather.live.session import LiveSession
from huntgather.sim.simulator import Simulator


class Room(Protocol):
    """What a person looks at: a simulator, and the readings the session last took."""

    @property
    def sim(self) -> Simulator:
        """The simulator whose robot and balls are seen."""
        ...

    @property
    def readings(self) -> Any:
        """The readings shown (the session's, which may lag the simulator's)."""
        ...


class SchemeState:
    """The window's graded keys as the person reads them off the screen (s and d)."""

    def __init__(self, drive: DriveInput) -> None:
        self._keys = drive.keys

    @property
    def s(self) -> float:
        """The speed setting."""
        return self._keys.speed

    @property
    def d(self) -> float:
        """The turn setting."""
        return self._keys.turn


def view_of(session: Room) -> dict[str, Any]:
    """What a person sees in the window at this moment: the robot, the balls, the readings."""
    sim = session.sim
    x, y = sim.targets.positions(sim.time, sim.scene.width, sim.scene.height)
    ids = sim.present[0].nonzero()[0]
    balls = np.empty((len(ids), 2))
    balls[:, 0], balls[:, 1] = np.asarray(x)[0, ids], np.asarray(y)[0, ids]
    wheels = np.abs(sim.wheels[0])
    return {
        "pose": sim.pose[0].copy(),
        "in_contact": bool(sim.in_contact[0]),
        "speed": float(np.add.reduce(wheels) / len(wheels)),  # the mean, as sum / n
        "balls": balls,
        "ball_ids": ids,
        "ball_r": float(np.asarray(sim.targets.r)[0, 0]),
        "readings": np.asarray(session.readings).copy(),
    }


class Seat:
    """A scripted person at the window: each frame, a look at the view and what they hold."""

    def __init__(
        self,
        kind: str,
        seed: int,
        session: LiveSession,
        drive: DriveInput,
        correct_after: float | None = None,
    ) -> None:
        self.kind, self.session, self.correct_after = kind, session, correct_after
        self.takeover = False
        self.person: Person = PEOPLE[kind](seed)
        if isinstance(self.person, GradedKeysPerson):
            self.person.scheme = SchemeState(drive)
        self.person.reset(session.world.config)
        self.round = session.round
        self.keys: frozenset[str] = frozenset()
        self.axes: tuple[float, float] | None = None

    def look(self) -> None:
        """Decide this frame's keys (or stick) from the view now."""
        if self.session.round != self.round:
            self.round = self.session.round
            self.person.new_round()
        session = self.session
        if (
            self.correct_after is not None
            and session.mode == "teach"
            and session.time >= self.correct_after - 1e-9
        ):
            session.set_mode("watch")  # the W key: from now on the network drives
        view = view_of(session)
        out = self.person.frame(view)
        if session.mode == "watch":
            net = session.network
            wheels = np.minimum(np.maximum(net.motor_values(session.network_outputs), -1.0), 1.0)
            self.takeover = self.person.take_over(view, wheels)
        if isinstance(self.person, GamepadPerson):
            self.keys, self.axes = frozenset(), (float(out[0]), float(out[1]))
        else:
            self.keys, self.axes = frozenset(out), None


__all__ = ["Room", "SchemeState", "Seat", "view_of"]
