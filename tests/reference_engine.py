"""The numpy reference (oracle) for the compiled engine: the Simulator and the runner loop.

The engine as it was written before it was compiled: B robots stepped together with numpy,
one step at a time, and networks driving them through einsum. Tests compare the compiled
engine with it; it shares only huntgather's data classes and the event/schedule helpers.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from huntgather.sim.episode import Episode, metrics_dict
from huntgather.sim.network import Network
from huntgather.sim.robot import DT, Robot
from huntgather.sim.scene import Scene
from huntgather.sim.sensors import noisy  # random draws, not geometry: shared with the engine
from huntgather.sim.simulator import Event, due
from huntgather.sim.world import World
from reference_geometry import (
    inside_convex,
    integrate,
    motor_response,
    point_segment_distance,
    positions,
    readings_from_distances,
    sensor_distances,
    walled_segments,
)

F64 = NDArray[np.float64]

#: SPEC "The world": at rest means slower than this (m/s) ...
REST_SPEED = 0.01
#: ... for this long (s), with the front of the body this close (m) to a target's edge.
REST_TIME = 0.5
REST_RADIUS = REST_SPEED * REST_TIME
GATHER_DISTANCE = 0.15
COVERAGE_CELL = 0.1
_EPS = 1e-9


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
    moved = np.hypot(front[:, 0] - anchor[:, 0], front[:, 1] - anchor[:, 1]) > REST_RADIUS
    reset = ~slow & moved
    anchor = np.where((slow | reset)[:, None], front, anchor)
    return anchor, np.where(reset, 0.0, rest_time + dt)


class Simulator:
    """State of B robots in B worlds, advanced one 10 ms step at a time."""

    def __init__(
        self, scene: Scene, robot: Robot, rngs: Sequence[np.random.Generator], dt: float = DT
    ) -> None:
        if len(rngs) != scene.size:
            raise ValueError("one generator per world is needed")
        self.scene, self.robot, self.rngs, self.dt = scene, robot, list(rngs), dt
        b, s = scene.size, robot.n_sensors
        self.step_index = 0
        self.pose = np.array([w.start for w in scene.worlds], dtype=float)
        self.wheels = np.zeros((b, 2))
        self.targets = dataclasses.replace(
            scene.targets,
            x0=scene.targets.x0.copy(),
            y0=scene.targets.y0.copy(),
            kind=scene.targets.kind.copy(),
        )
        self.present = scene.targets.on.copy()
        self.readings = np.zeros((b, s))
        self.in_contact = np.zeros(b, dtype=bool)
        self.collisions = np.zeros(b, dtype=int)
        self.contact_time = np.zeros(b)
        self.rest_time = np.zeros(b)
        self.rest_anchor = np.stack(robot.front(self.pose), axis=1)
        self.longest_stall = np.zeros(b)
        self.gathered = np.zeros(b, dtype=int)
        self.first_gather = np.full(b, np.nan)
        self.distance = np.zeros(b)
        self.done = np.zeros(b, dtype=bool)
        self.end_time = np.full(b, np.nan)
        self.events: list[list[Event]] = [[] for _ in range(b)]
        self._rates = [sc.rate_hz for sc in robot.config.sensors]
        self._end_on_collision = np.array([w.config.end_on_collision for w in scene.worlds])
        self._touch = np.array([w.config.gather == "touch" for w in scene.worlds])
        self._replace = np.array([w.config.on_gather == "replace" for w in scene.worlds])
        self._init_coverage()
        self._mark_coverage()

    @property
    def time(self) -> float:
        """Simulated time, seconds."""
        return self.step_index * self.dt

    def sense(self) -> F64:
        """Sensor readings (B, S) at the current time, sampled and held at each sensor's rate."""
        due_now = np.array([due(self.step_index, r, self.dt) for r in self._rates])
        if due_now.any():
            dist = sensor_distances(
                self.scene, self.robot, self.pose, self.time, self.targets, self.present
            )
            fresh = readings_from_distances(self.robot, dist)
            rows = np.flatnonzero(~self.done)
            fresh = noisy(fresh, np.where(due_now, self.robot.reliability, 1.0), self.rngs, rows)
            self.readings = np.where(due_now, fresh, self.readings)
        return self.readings

    def step(self, motors: F64) -> None:
        """Drive every robot with motor commands (B, 2) for one step, then check events."""
        motors = np.where(self.done[:, None], 0.0, np.asarray(motors, dtype=float))
        self.wheels = motor_response(self.robot, self.wheels, motors, self.dt)
        self.wheels[self.done] = 0.0
        left, right = self.wheels[:, 0], self.wheels[:, 1]
        self.pose = integrate(self.pose, left, right, self.robot.config.wheel_base, self.dt)
        live = ~self.done
        self.distance += np.where(live, np.abs(0.5 * (left + right)) * self.dt, 0.0)
        self.step_index += 1
        self._collisions(live)
        self._gathering(live)
        self._mark_coverage()

    # ----------------------------------------------------------------- events
    def _body_overlap(self) -> NDArray[np.bool_]:
        sc, rb = self.scene, self.robot.config.body_radius
        cx, cy = self.robot.body_centre(self.pose)
        dx, dy = positions(sc.discs, self.time, sc.width, sc.height)
        hit = np.any(
            sc.discs.on & (np.hypot(dx - cx[:, None], dy - cy[:, None]) < sc.discs.r + rb), axis=1
        )
        seg, seg_on = walled_segments(sc)
        ds = point_segment_distance(
            cx[:, None], cy[:, None], seg[..., 0], seg[..., 1], seg[..., 2], seg[..., 3]
        )
        hit |= np.any(seg_on & (ds < rb), axis=1)
        ex, ey = sc.poly_edges
        inside = inside_convex(
            cx[:, None, None], cy[:, None, None], sc.poly_x, sc.poly_y, ex, ey, sc.poly_v
        )
        return hit | np.any(inside & sc.poly_on, axis=1)

    def _collisions(self, live: NDArray[np.bool_]) -> None:
        overlap = self._body_overlap() & live
        self.contact_time += np.where(overlap, self.dt, 0.0)
        started = overlap & ~self.in_contact
        self.in_contact = overlap
        for b in np.flatnonzero(started):
            self.collisions[b] += 1
            self._event(b, "collision")
        self._finish(started & self._end_on_collision, "collision")

    def _target_gaps(self) -> F64:
        """Distance from each robot's front to each target's edge, inf when gone, (B, T)."""
        fx, fy = self.robot.front(self.pose)
        tx, ty = positions(self.targets, self.time, self.scene.width, self.scene.height)
        gap = np.hypot(tx - fx[:, None], ty - fy[:, None]) - self.targets.r
        return np.where(self.present, gap, np.inf)

    def _gathering(self, live: NDArray[np.bool_]) -> None:
        slow = np.max(np.abs(self.wheels), axis=1) < REST_SPEED
        front = np.stack(self.robot.front(self.pose), axis=1)
        self.rest_anchor, rest = rest_update(slow, front, self.rest_anchor, self.rest_time, self.dt)
        self.rest_time = np.where(live, rest, 0.0)
        gaps = self._target_gaps()
        near = np.min(gaps, axis=1) <= GATHER_DISTANCE
        resting = self.rest_time >= REST_TIME - _EPS
        stall = np.where(resting & live & ~near, self.rest_time, 0.0)
        self.longest_stall = np.maximum(self.longest_stall, stall)
        if self._touch.any():
            cx, cy = self.robot.body_centre(self.pose)
            tx, ty = positions(self.targets, self.time, self.scene.width, self.scene.height)
            body_gap = np.hypot(tx - cx[:, None], ty - cy[:, None]) - self.targets.r
            touch_gap = np.where(self.present, body_gap - self.robot.config.body_radius, np.inf)
        rested = resting & near & ~self._touch
        for b in np.flatnonzero(live & (rested | self._touch)):
            if self._touch[b]:
                hits = np.flatnonzero(touch_gap[b] <= 0.0)
                if hits.size == 0:
                    continue
                j = int(hits[np.argmin(touch_gap[b, hits])])
            else:
                j = int(np.argmin(gaps[b]))
            self._gather(b, j)

    def _gather(self, b: int, j: int) -> None:
        self.gathered[b] += 1
        if np.isnan(self.first_gather[b]):
            self.first_gather[b] = self.time
        self.rest_time[b] = 0.0
        self._event(b, "gather", j)
        if self._replace[b]:
            world = self.scene.worlds[b]
            tx, ty = positions(self.targets, self.time, self.scene.width, self.scene.height)
            avoid = [
                (float(tx[b, k]), float(ty[b, k]), float(self.targets.r[b, k]))
                for k in np.flatnonzero(self.present[b])
                if k != j
            ]
            cx, cy = self.robot.body_centre(self.pose[b])
            avoid.append((float(cx), float(cy), 0.5))
            x, y = world.random_target_position(self.rngs[b], float(self.targets.r[b, j]), avoid)
            self.targets.x0[b, j], self.targets.y0[b, j] = x, y
            self.targets.kind[b, j] = 0
        else:
            self.present[b, j] = False
            if not self.present[b].any():
                self._finish(np.arange(self.scene.size) == b, "all-gathered")

    def _event(self, b: int, kind: str, index: int = -1) -> None:
        x, y = self.pose[b, 0], self.pose[b, 1]
        self.events[b].append(Event(round(self.time, 9), kind, float(x), float(y), index))

    def _finish(self, which: NDArray[np.bool_], reason: str) -> None:
        for b in np.flatnonzero(which & ~self.done):
            self.done[b] = True
            self.end_time[b] = self.time
            self._event(b, f"end:{reason}")

    # --------------------------------------------------------------- coverage
    def _init_coverage(self) -> None:
        nx = int(np.ceil(np.max(self.scene.width) / COVERAGE_CELL - _EPS))
        ny = int(np.ceil(np.max(self.scene.height) / COVERAGE_CELL - _EPS))
        self.visited = np.zeros((self.scene.size, nx, ny), dtype=bool)
        reach = int(np.ceil(self.robot.config.body_radius / COVERAGE_CELL)) + 1
        off = np.arange(-reach, reach + 1)
        self._stencil = np.stack(np.meshgrid(off, off, indexing="ij"), -1).reshape(-1, 2)
        self._cells_x = np.ceil(self.scene.width / COVERAGE_CELL - _EPS).astype(int)
        self._cells_y = np.ceil(self.scene.height / COVERAGE_CELL - _EPS).astype(int)

    def _mark_coverage(self) -> None:
        cx, cy = self.robot.body_centre(self.pose)
        ix = np.floor(cx / COVERAGE_CELL).astype(int)[:, None] + self._stencil[:, 0]
        iy = np.floor(cy / COVERAGE_CELL).astype(int)[:, None] + self._stencil[:, 1]
        ccx, ccy = (ix + 0.5) * COVERAGE_CELL, (iy + 0.5) * COVERAGE_CELL
        inside = np.hypot(ccx - cx[:, None], ccy - cy[:, None]) <= self.robot.config.body_radius
        inside &= (ix >= 0) & (iy >= 0) & (ix < self._cells_x[:, None])
        inside &= (iy < self._cells_y[:, None]) & ~self.done[:, None]
        b = np.broadcast_to(np.arange(self.scene.size)[:, None], ix.shape)
        self.visited[b[inside], ix[inside], iy[inside]] = True

    @property
    def coverage(self) -> F64:
        """Fraction of each arena's cells that the body has covered, (B,)."""
        return self.visited.sum(axis=(1, 2)) / (self._cells_x * self._cells_y)


class ControllerBank:
    """Networks for a batch, stacked so that one matrix product serves every robot.

    All networks in a bank share recurrence and shape; weights and unit type may differ.
    """

    def __init__(self, networks: Sequence[Network], robot: Robot) -> None:
        first = networks[0]
        for net in networks:
            if (net.recurrent, net.weights.shape, net.motors.shape) != (
                first.recurrent,
                first.weights.shape,
                first.motors.shape,
            ):
                raise ValueError("every network in a batch must have the same shape and units")
        unknown = [n for n in first.inputs if n not in robot.names]
        if unknown:
            raise ValueError(
                f"controller input {unknown[0]!r} is not a sensor of this robot "
                f"(its sensors: {', '.join(robot.names)})"
            )
        self.index = np.array([robot.names.index(n) for n in first.inputs])
        self.weights = np.stack([n.weights for n in networks])
        self.bias = np.stack([n.bias for n in networks])
        self.motors = np.stack([n.motors for n in networks])
        self.threshold = np.array([n.threshold for n in networks])[:, None]
        self.recurrent = first.recurrent
        self.previous = np.zeros(self.bias.shape)

    def act(self, readings: F64) -> tuple[F64, F64]:
        """Unit outputs (B, U) and motor commands (B, 2) for sensor readings (B, S)."""
        x = readings[:, self.index]
        if self.recurrent:
            x = np.concatenate([x, self.previous], axis=1)
        act = np.einsum("bui,bi->bu", self.weights, x) + self.bias
        out = np.where(self.threshold, (act > 0.0).astype(float), act)
        self.previous = out
        return out, np.einsum("bmu,bu->bm", self.motors, out)


def _generators(seeds: Sequence[int]) -> list[np.random.Generator]:
    return [np.random.default_rng(int(s)) for s in seeds]


def run_batch(
    worlds: Sequence[World],
    robot: Robot,
    controllers: Network | Sequence[Network],
    seconds: float,
    seeds: Sequence[int],
    record: bool = True,
) -> list[Episode]:
    """Run one robot per world, each with its own seed, all stepped together.

    World i with seed i gives the same episode whichever other worlds share the batch.
    """
    if len(worlds) != len(seeds):
        raise ValueError("one seed per world is needed")
    rngs = _generators(seeds)
    concrete = [w.populate(g) for w, g in zip(worlds, rngs, strict=True)]
    nets = [controllers] * len(worlds) if isinstance(controllers, Network) else list(controllers)
    if len(nets) != len(worlds):
        raise ValueError(f"one controller per world is needed: {len(nets)} for {len(worlds)}")
    scene = Scene.from_worlds(concrete)
    sim = Simulator(scene, robot, rngs)
    bank = ControllerBank(nets, robot)
    steps = round(seconds / DT)
    b, s, u = scene.size, robot.n_sensors, bank.bias.shape[1]
    poses = np.empty((steps + 1, b, 3)) if record else None
    readings = np.empty((steps, b, s)) if record else None
    outputs = np.empty((steps, b, u)) if record else None
    motors_log = np.empty((steps, b, 2)) if record else None
    resting = np.empty((steps, b)) if record else None
    if record:
        poses[0] = sim.pose
    rate = robot.config.controller_rate_hz
    out, motors = np.zeros((b, u)), np.zeros((b, 2))
    last = 0
    for k in range(steps):
        x = sim.sense()
        if due(k, rate):
            out, motors = bank.act(x)
        sim.step(motors)
        last = k + 1
        if record:
            poses[k + 1], readings[k], outputs[k], motors_log[k] = sim.pose, x, out, motors
            resting[k] = sim.rest_time
        if sim.done.all():
            break
    coverage = sim.coverage
    episodes = []
    for i in range(b):
        end = last if np.isnan(sim.end_time[i]) else round(sim.end_time[i] / DT)
        dur = end * DT
        metrics = metrics_dict(
            dur,
            sim.gathered[i],
            int(scene.targets.on[i].sum()),
            sim.first_gather[i],
            sim.collisions[i],
            sim.contact_time[i],
            sim.distance[i],
            coverage[i],
            sim.longest_stall[i],
        )
        empty = np.empty((0, 0))
        episodes.append(
            Episode(
                world=concrete[i],
                times=np.arange(end + 1) * DT,
                poses=poses[: end + 1, i].copy() if record else empty,
                readings=readings[:end, i].copy() if record else empty,
                outputs=outputs[:end, i].copy() if record else empty,
                motors=motors_log[:end, i].copy() if record else empty,
                rest_time=resting[:end, i].copy() if record else np.empty(0),
                events=sim.events[i],
                metrics=metrics,
                seed=int(seeds[i]),
                controller=nets[i].name,
            )
        )
    return episodes
