"""Scripted teachers: they press the keys a person would, so every experiment runs unattended.

A teacher looks at the simulator (with privileged knowledge of the world, as a person watching
the screen has) and returns a command name for robot 0. `Humanised` adds what makes a person
imperfect: a reaction delay and the occasional wrong key. Teachers only read state.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from huntgather.config import RobotConfig, SensorConfig
from huntgather.sim.robot import DT, TARGET, Robot
from huntgather.sim.sensors import readings_from_distances, sensor_distances
from huntgather.sim.simulator import Simulator

#: Probe beams a demonstrator "sees" with: 15° wide, every 15° from -90° to +90°, range 1 m.
PROBE_ANGLES = np.arange(-90, 91, 15)


class Teacher(Protocol):
    """Anything that picks a command for robot 0 of a simulator at each step."""

    def reset(self, rng: np.random.Generator) -> None:
        """Start a new session, drawing any randomness from rng."""

    def command(self, sim: Simulator) -> str:
        """The command to drive with now."""

    @property
    def done(self) -> bool:
        """Whether the teacher has finished (a route follower at the end of its route)."""


def _probe_robot(robot: Robot) -> Robot:
    reach = robot.config.body_offset + robot.config.body_radius
    probes = [
        SensorConfig(
            name=f"probe{a}",
            kind="obstacle",
            direction_deg=float(a),
            beam_deg=15.0,
            range=1.0,
            mount=(reach, 0.0),
        )
        for a in PROBE_ANGLES
    ]
    return Robot(RobotConfig(**{**robot.config.model_dump(exclude={"sensors"}), "sensors": probes}))


@dataclass
class Demonstrator:
    """Drives as a careful person with a few keys would: avoid, approach, stop, explore.

    Attributes:
        robot: the robot being driven (its geometry places the probes).
        near: turn away when the way ahead is clearer than this (m).
        release: stop turning once the way ahead is clearer than this (m).
        stop_gap: stop when the front is this close to a target's edge (m).
        slow_gap: closer than this, close in by tapping forward and stop (m); 0: never.
        veer_gap: closer than this to something ahead (but further than `near`), veer off
            by tapping the turn key, more often the closer it is (m); 0: never.
        aim: turn towards a target only when it is further off the heading than this (rad);
            the sensors' beams overlap over +-15 deg, so nearer the middle both see it alike.
        steer_by_beams: steer towards a target by what the robot's own two target beams read
            (turn to the side that reads more), as a person watching the sensor display would;
            the keys then follow the readings exactly, which a single layer can learn.
        prefer: "left", "right" or None: the side chosen when both are about as clear, and by
            how much it is favoured (`bias`: 0.3 counts the preferred side 30 % clearer).
        explore_every: mean seconds between exploratory turns in open space (0: never; open
            space is explored by driving on, and turns without a reason teach noise).
        back_gap: closer than this to something ahead (m), back off with the reverse key
            before turning away, as a person about to hit it would (reverse drives the motors
            at -1, so only linear units can follow it); 0: never.
    """

    robot: Robot
    near: float = 0.5
    release: float = 0.7
    stop_gap: float = 0.1
    slow_gap: float = 0.0
    aim: float = np.radians(20)
    veer_gap: float = 0.0
    steer_by_beams: bool = False
    prefer: str | None = None
    bias: float = 0.3
    explore_every: float = 0.0
    back_gap: float = 0.0
    _probe: Robot = field(init=False, repr=False)
    _turn: str | None = field(default=None, init=False)
    _turn_left_s: float = field(default=0.0, init=False)
    # None until reset, which every use follows.
    _rng: np.random.Generator = field(default=None, init=False)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        self._probe = _probe_robot(self.robot)

    @property
    def done(self) -> bool:
        """A demonstrator never runs out of things to show."""
        return False

    def reset(self, rng: np.random.Generator) -> None:
        """Forget any turn in progress."""
        self._rng, self._turn, self._turn_left_s = rng, None, 0.0

    def command(self, sim: Simulator) -> str:
        """Steer to a target in view and stop at it; else turn away from what is close; else on."""
        clear = sensor_distances(
            sim.scene, self._probe, sim.pose[:1], sim.time, sim.targets, sim.present
        )[0]
        # What the robot's own left and right obstacle beams cover, seen exactly.
        ahead_left = float(np.min(clear[(PROBE_ANGLES >= -15) & (PROBE_ANGLES <= 45)]))
        ahead_right = float(np.min(clear[(PROBE_ANGLES >= -45) & (PROBE_ANGLES <= 15)]))
        nearest = min(ahead_left, ahead_right)
        target = self._target_in_view(sim)
        if target is not None and (nearest > 0.25 or target[1] < nearest):
            self._turn = None
            bearing, gap = target
            if gap <= self.stop_gap:
                return "stop"
            side = self._target_side(sim) if self.steer_by_beams else None
            if side is not None:
                return side
            if not self.steer_by_beams and abs(bearing) > self.aim:
                return "left" if bearing > 0 else "right"
            if gap < self.slow_gap and self.slow_gap > self.stop_gap:
                # Close in gently, tapping forward and stop: forward for a share of the time
                # that shrinks with the gap, at random moments so that any sampling rate sees
                # the same share.
                share = (gap - self.stop_gap) / (self.slow_gap - self.stop_gap)
                return "forward" if self._rng.random() < share else "stop"
            return "forward"
        if nearest < self.back_gap:
            return "reverse"
        if self._turn is not None:
            self._turn_left_s -= DT
            if nearest > self.release and self._turn_left_s <= 0:
                self._turn = None
            else:
                return self._turn
        if nearest < self.near or float(np.min(clear)) < 0.12:
            self._turn = self._side(ahead_left, ahead_right, clear)
            self._turn_left_s = 0.0
            return self._turn
        if nearest < self.veer_gap and self.veer_gap > self.near:
            # Veer off early, tapping the key away from the nearer side for a share of the
            # time that grows as the way ahead closes in.
            share = (self.veer_gap - nearest) / (self.veer_gap - self.near)
            if self._rng.random() < share:
                return self._side(ahead_left, ahead_right, clear)
        if self.explore_every > 0 and self._rng.random() < DT / self.explore_every:
            self._turn = self._side(ahead_left, ahead_right, clear)
            self._turn_left_s = float(self._rng.uniform(0.4, 1.2))
            return self._turn
        return "forward"

    def _side(self, ahead_left: float, ahead_right: float, clear: np.ndarray) -> str:
        """Away from the nearer side; on a tie (a wall head-on), towards the wider opening."""
        if abs(ahead_left - ahead_right) > 0.05 and self.prefer is None:
            return "right" if ahead_left < ahead_right else "left"
        left = float(np.mean(clear[PROBE_ANGLES > 0])) + ahead_left
        right = float(np.mean(clear[PROBE_ANGLES < 0])) + ahead_right
        favour = 1.0 + self.bias
        if self.prefer == "left":
            left *= favour
        elif self.prefer == "right":
            right *= favour
        return "left" if left >= right else "right"

    def _target_side(self, sim: Simulator) -> str | None:
        """'left' or 'right' if one target beam reads clearly more than the other, else None."""
        dist = sensor_distances(
            sim.scene, self.robot, sim.pose[:1], sim.time, sim.targets, sim.present
        )
        read = readings_from_distances(self.robot, dist)[0]
        kind = self.robot.kind
        beams = np.flatnonzero(kind == TARGET)
        if beams.size != 2:
            return None
        left, right = read[beams[0]], read[beams[1]]
        if left > right + 0.05:
            return "left"
        if right > left + 0.05:
            return "right"
        return None

    def _target_in_view(self, sim: Simulator) -> tuple[float, float] | None:
        """Bearing (from the heading) and gap to the nearest target the sensors could see."""
        fx, fy = self.robot.front(sim.pose[0])
        tx, ty = sim.targets.positions(sim.time, sim.scene.width, sim.scene.height)
        best = None
        for j in np.flatnonzero(sim.present[0]):
            dx, dy = tx[0, j] - fx, ty[0, j] - fy
            gap = float(np.hypot(dx, dy) - sim.targets.r[0, j])
            bearing = float((np.arctan2(dy, dx) - sim.pose[0, 2] + np.pi) % (2 * np.pi) - np.pi)
            if gap <= 1.0 and abs(bearing) <= np.radians(45) and (best is None or gap < best[1]):
                best = (bearing, gap)
        return best


@dataclass
class RouteFollower:
    """Drives a prescribed path of waypoints with the arrow keys (paper Fig 5a, 6a).

    Attributes:
        waypoints: points to visit in order (m).
        reach: a waypoint counts as reached within this distance of the axle (m).
        tolerance: steer only when the waypoint is further off the heading than this (rad).
        prefer: "left" to turn left sooner than right (a person's bias), or None.
        loops: how many times to drive the route.
    """

    waypoints: Sequence[tuple[float, float]]
    reach: float = 0.15
    tolerance: float = np.radians(8)
    prefer: str | None = None
    loops: int = 1
    _next: int = field(default=0, init=False)

    @property
    def done(self) -> bool:
        """Whether the last waypoint has been reached."""
        return self._next >= len(self.waypoints) * self.loops

    def reset(self, rng: np.random.Generator) -> None:
        """Start from the first waypoint."""
        self._next = 0

    def command(self, sim: Simulator) -> str:
        """Steer towards the next waypoint; stop at the end of the route."""
        x, y, th = sim.pose[0]
        while not self.done:
            wx, wy = self.waypoints[self._next % len(self.waypoints)]
            if np.hypot(wx - x, wy - y) > self.reach:
                break
            self._next += 1
        if self.done:
            return "stop"
        bearing = (np.arctan2(wy - y, wx - x) - th + np.pi) % (2 * np.pi) - np.pi
        left_tol = self.tolerance * (0.5 if self.prefer == "left" else 1.0)
        if bearing > left_tol:
            return "left"
        if bearing < -self.tolerance:
            return "right"
        return "forward"


@dataclass
class Humanised:
    """A teacher with a person's reaction delay and an occasional wrong key.

    Attributes:
        teacher: the teacher whose keys are delayed and garbled.
        delay: reaction time (s): commands take effect this much later.
        wrong_key: chance per second of pressing a wrong key, held for `slip` seconds.
        slip: how long a wrong key is held (s).
    """

    teacher: Teacher
    delay: float = 0.0
    wrong_key: float = 0.0
    slip: float = 0.3
    keys: Sequence[str] = ("forward", "left", "right", "stop")
    _queue: deque = field(default_factory=deque, init=False)
    _slip_left: float = field(default=0.0, init=False)
    _slip_key: str = field(default="forward", init=False)
    # None until reset, which every use follows.
    _rng: np.random.Generator = field(default=None, init=False)  # type: ignore[assignment]

    @property
    def done(self) -> bool:
        """Done when the wrapped teacher is."""
        return self.teacher.done

    def reset(self, rng: np.random.Generator) -> None:
        """Reset the wrapped teacher and the delay line."""
        self._rng = rng
        self.teacher.reset(rng)
        self._queue = deque(["forward"] * round(self.delay / DT))
        self._slip_left = 0.0

    def command(self, sim: Simulator) -> str:
        """The wrapped teacher's command from `delay` ago, unless a wrong key is down."""
        self._queue.append(self.teacher.command(sim))
        intended = self._queue.popleft()
        if self._slip_left > 0:
            self._slip_left -= DT
            return self._slip_key
        if self.wrong_key > 0 and self._rng.random() < self.wrong_key * DT:
            self._slip_key = str(self._rng.choice([k for k in self.keys if k != intended]))
            self._slip_left = self.slip
            return self._slip_key
        return intended
