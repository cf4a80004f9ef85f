"""The batched simulator: B robots, each in its own world, stepped together.

The physics is compiled once, in huntgather.kernels; this class holds a batch's state and calls
the kernels a step at a time, adding what needs Python: presence-sensor noise from each world's
Generator, re-placing gathered targets, and the event list. The engine knows nothing of
controllers: each step takes motor commands, so that a network, a teacher or an outside agent
can drive. (runner.run_batch runs whole network-driven episodes in one fused kernel instead.)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from huntgather.kernels import bodies, step
from huntgather.kernels import constants as k
from huntgather.kernels.constants import (
    COVERAGE_CELL,
    EPS,
    GATHER_DISTANCE,
    REST_RADIUS,
    REST_SPEED,
    REST_TIME,
)
from huntgather.kernels.layout import State, new_state
from huntgather.sim.robot import DT, Robot
from huntgather.sim.scene import Scene
from huntgather.sim.sensors import noisy, sense_scene

F64 = NDArray[np.float64]
_EPS = EPS

__all__ = [
    "COVERAGE_CELL",
    "GATHER_DISTANCE",
    "REST_RADIUS",
    "REST_SPEED",
    "REST_TIME",
    "Event",
    "Simulator",
    "due",
    "rest_update",
    "schedule",
]


def rest_update(
    slow: NDArray[np.bool_], front: F64, anchor: F64, rest_time: F64, dt: float
) -> tuple[F64, F64]:
    """One step of the at-rest clock: the new anchor point and the time at rest so far.

    A robot is resting over a step if both wheels are slower than REST_SPEED, or if its front
    is still within REST_RADIUS of the anchor, the point where it last was slow or settled.

    Args:
        slow: whether both wheels are below REST_SPEED, (B,).
        front: the front of the body now, (B, 2).
        anchor: the anchor so far, (B, 2).
        rest_time: time at rest so far, (B,).
        dt: the step.
    """
    return bodies.rest_steps(
        np.ascontiguousarray(slow, dtype=bool),
        np.ascontiguousarray(front, dtype=float),
        np.ascontiguousarray(anchor, dtype=float),
        np.ascontiguousarray(rest_time, dtype=float),
        float(dt),
    )


@dataclass(frozen=True)
class Event:
    """Something that happened in a run: a collision starting, a target gathered, an end."""

    time: float
    kind: str
    x: float
    y: float
    index: int = -1

    def to_dict(self) -> dict[str, float | int | str]:
        """A JSON-ready form."""
        return dataclasses.asdict(self)


def due(step: int, rate_hz: float | None, dt: float = DT) -> bool:
    """Whether a process running at rate_hz (None: every step) samples at this step."""
    if rate_hz is None or step == 0:
        return True
    return bool(np.floor(step * dt * rate_hz + _EPS) > np.floor((step - 1) * dt * rate_hz + _EPS))


def schedule(steps: int, rate_hz: float | None, dt: float = DT) -> NDArray[np.bool_]:
    """`due` for steps 0 .. steps - 1 at once (the same arithmetic, elementwise), (steps,)."""
    out = np.ones(steps, dtype=bool)
    if rate_hz is not None and steps > 1:
        n = np.arange(1, steps)
        out[1:] = np.floor(n * dt * rate_hz + _EPS) > np.floor((n - 1) * dt * rate_hz + _EPS)
    return out


class Simulator:
    """State of B robots in B worlds, advanced one 10 ms step at a time.

    The state arrays (pose, wheels, present, collisions, ...) are views of one kernels.State
    that each step updates in place; copy them to keep a value.
    """

    def __init__(
        self, scene: Scene, robot: Robot, rngs: Sequence[np.random.Generator], dt: float = DT
    ) -> None:
        if len(rngs) != scene.size:
            raise ValueError("one generator per world is needed")
        for w, h in {(float(w), float(h)) for w, h in zip(scene.width, scene.height, strict=True)}:
            robot.check_fits(w, h)
        self.scene, self.robot, self.rngs, self.dt = scene, robot, list(rngs), dt
        self.step_index = 0
        self.targets = dataclasses.replace(
            scene.targets,
            x0=scene.targets.x0.copy(),
            y0=scene.targets.y0.copy(),
            kind=scene.targets.kind.copy(),
        )
        pose = np.array([w.start for w in scene.worlds], dtype=float)
        front = np.stack(robot.front(pose), axis=1)
        self.state: State = new_state(pose, scene.targets.on, front, scene.coverage_grid)
        self.readings = np.zeros((scene.size, robot.n_sensors))
        self.events: list[list[Event]] = [[] for _ in range(scene.size)]
        self._body = robot.body_table(dt)
        self._rates = [sc.rate_hz for sc in robot.config.sensors]
        # made once: every sensor sampled every step, and none with noise, is the common case
        self._every_step = all(r is None for r in self._rates)
        self._reliability = robot.reliability
        self._noiseless = bool(np.all(self._reliability >= 1.0))
        self._frame_columns = np.array([k.X, k.Y, k.COS, k.SIN])
        step.cover_batch(scene.arrays, self._body, self.state)

    # ------------------------------------------------------------- state views
    @property
    def pose(self) -> F64:
        """Axle poses (x, y, heading), (B, 3)."""
        return self.state.sf[:, k.X : k.TH + 1]

    @property
    def wheels(self) -> F64:
        """Wheel speeds (m/s), (B, 2)."""
        return self.state.sf[:, k.WL : k.WR + 1]

    @property
    def present(self) -> NDArray[np.bool_]:
        """Which targets are still there, (B, T)."""
        return self.state.present

    @property
    def in_contact(self) -> NDArray[np.bool_]:
        """Whether each body overlaps an obstacle or wall now (a copy), (B,)."""
        touching: NDArray[np.bool_] = self.state.si[:, k.IN_CONTACT] != 0
        return touching

    @property
    def collisions(self) -> NDArray[np.int64]:
        """Contacts begun so far, (B,)."""
        return self.state.si[:, k.COLLISIONS]

    @property
    def contact_time(self) -> F64:
        """Seconds spent overlapping, (B,)."""
        return self.state.sf[:, k.CONTACT]

    @property
    def rest_time(self) -> F64:
        """Seconds at rest so far, by the rest clock, (B,)."""
        return self.state.sf[:, k.REST]

    @property
    def rest_anchor(self) -> F64:
        """Where each rest clock's anchor is, (B, 2)."""
        return self.state.sf[:, k.ANCHOR_X : k.ANCHOR_Y + 1]

    @property
    def longest_stall(self) -> F64:
        """Longest rest away from any target so far, (B,)."""
        return self.state.sf[:, k.STALL]

    @property
    def gathered(self) -> NDArray[np.int64]:
        """Targets gathered so far, (B,)."""
        return self.state.si[:, k.GATHERED]

    @property
    def first_gather(self) -> F64:
        """Time of the first gather (NaN before it), (B,)."""
        return self.state.sf[:, k.FIRST_GATHER]

    @property
    def distance(self) -> F64:
        """Path length of the axle so far (m), (B,)."""
        return self.state.sf[:, k.DIST]

    @property
    def done(self) -> NDArray[np.bool_]:
        """Whose episode has ended (a copy), (B,)."""
        done: NDArray[np.bool_] = self.state.si[:, k.DONE] != 0
        return done

    @property
    def visited(self) -> NDArray[np.bool_]:
        """Coverage cells the body has covered, (B, nx, ny)."""
        return self.state.visited

    @property
    def end_time(self) -> F64:
        """When each episode ended (NaN while running), (B,)."""
        end = self.state.si[:, k.END_STEP]
        return np.where(end >= 0, end * self.dt, np.nan)

    @property
    def time(self) -> float:
        """Simulated time, seconds."""
        return self.step_index * self.dt

    @property
    def coverage(self) -> F64:
        """Fraction of each arena's cells that the body has covered, (B,)."""
        wi = self.scene.arrays.wi
        return self.state.si[:, k.VISITED] / (wi[:, k.W_CELLS_X] * wi[:, k.W_CELLS_Y])

    # ------------------------------------------------------------------ steps
    def sense(self) -> F64:
        """Sensor readings (B, S) at the current time, sampled and held at each sensor's rate."""
        if self._every_step:
            due_now = None  # every sensor is due at every step
        else:
            due_now = np.array([due(self.step_index, r, self.dt) for r in self._rates])
            if not due_now.any():
                return self.readings
        where = self.state.sf[:, self._frame_columns]
        fresh = sense_scene(
            self.scene, self.robot, where, self.time, self.targets, self.present, True
        )
        if not self._noiseless:
            rows = (self.state.si[:, k.DONE] == 0).nonzero()[0]
            due_rel = (
                self._reliability if due_now is None else np.where(due_now, self._reliability, 1.0)
            )
            fresh = noisy(fresh, due_rel, self.rngs, rows)
        self.readings = fresh if due_now is None else np.where(due_now, fresh, self.readings)
        return self.readings

    def step(self, motors: F64) -> None:
        """Drive every robot with motor commands (B, 2) for one step, then check events."""
        motors = np.asarray(motors, dtype=float)
        if motors.shape != (self.scene.size, 2):
            motors = np.broadcast_to(motors, (self.scene.size, 2))
        motors = np.array(motors)  # the kernels' own copy
        live = step.move_batch(self.state, motors, self._body, self.dt)
        self.step_index += 1
        ev = step.settle_batch(
            self.scene.arrays,
            self.scene.discs.arrays,
            self.targets.arrays,
            self._body,
            self.state,
            live,
            self.step_index,
            self.dt,
        )
        # each world's events: contact, end by collision, target gathered (or -1), all gathered
        rows = ev.tolist()
        for b, (contact, crashed, gathered, _) in enumerate(rows):
            if contact or crashed or gathered >= 0:
                self._log(b, ev[b])
        for b, (_, _, _, all_gathered) in enumerate(rows):
            if all_gathered:
                self._event(b, "end:all-gathered")

    # ----------------------------------------------------------------- events
    def _log(self, b: int, ev: NDArray[np.int64]) -> None:
        if ev[0]:
            self._event(b, "collision")
        if ev[1]:
            self._event(b, "end:collision")
        if ev[2] >= 0:
            self._event(b, "gather", int(ev[2]))
            if self.scene.arrays.wi[b, k.W_REPLACE]:
                self._replace(b, int(ev[2]))

    def _replace(self, b: int, j: int) -> None:
        """Put gathered target j of world b somewhere free, drawn from the world's generator."""
        tx, ty = self.targets.positions(self.time, self.scene.width, self.scene.height)
        avoid = [
            (float(tx[b, m]), float(ty[b, m]), float(self.targets.r[b, m]))
            for m in np.flatnonzero(self.present[b])
            if m != j
        ]
        self._place_target(b, j, avoid)

    def _place_target(self, b: int, j: int, avoid: list[tuple[float, float, float]]) -> None:
        """Target j of world b at a free place clear of `avoid` and of the robot, static."""
        cx, cy = self.robot.body_centre(self.pose[b])
        spot = [*avoid, (float(cx), float(cy), 0.5)]
        world = self.scene.worlds[b]
        x, y = world.random_target_position(self.rngs[b], float(self.targets.r[b, j]), spot)
        self.targets.x0[b, j], self.targets.y0[b, j] = x, y
        self.targets.kind[b, j] = k.STATIC

    def put_down(self, b: int, pose: Sequence[float]) -> None:
        """Lift robot b and set it down at pose (x, y, heading), wheels still, as a person would.

        Its counts (collisions, gathered, coverage) carry on; its rest clock starts afresh.
        """
        x, y, th = (float(v) for v in pose)
        sf = self.state.sf[b]
        sf[k.X], sf[k.Y], sf[k.TH] = x, y, th
        sf[k.COS], sf[k.SIN] = np.cos(th), np.sin(th)
        sf[k.WL] = sf[k.WR] = 0.0
        sf[k.REST] = 0.0
        fx, fy = self.robot.front(self.pose[b])
        sf[k.ANCHOR_X], sf[k.ANCHOR_Y] = float(fx), float(fy)

    def scatter(self, b: int) -> None:
        """Every target of world b back, each at a fresh free place (a person scattering balls)."""
        avoid: list[tuple[float, float, float]] = []
        for j in np.flatnonzero(self.scene.targets.on[b]):
            self._place_target(b, int(j), avoid)
            t = self.targets
            avoid.append((float(t.x0[b, j]), float(t.y0[b, j]), float(t.r[b, j])))
            self.present[b, j] = True

    def _event(self, b: int, kind: str, index: int = -1) -> None:
        x, y = self.pose[b, 0], self.pose[b, 1]
        self.events[b].append(Event(round(self.time, 9), kind, float(x), float(y), index))
