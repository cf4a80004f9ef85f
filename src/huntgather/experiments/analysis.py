"""Reading episodes after the fact: wheel speeds, rests, and the paper's failure cases (Fig 3)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from huntgather.config import DiscObstacle, PolygonObstacle, SegmentObstacle
from huntgather.sim.episode import Episode
from huntgather.sim.geometry import point_segment_distance
from huntgather.sim.robot import DT, TARGET, Robot
from huntgather.sim.simulator import GATHER_DISTANCE, REST_SPEED, REST_TIME, rest_update

F64 = NDArray[np.float64]

#: A stop counts as a premature halt once it has lasted this long (s).
HALT_SECONDS = 2.0
#: A collision counts as "attracted by a target" when a target lies this close to the body (m).
TARGET_NEAR_COLLISION = 0.5

FAILURES = {
    "unexplored": "wandered without ever sensing a target: a region left unexplored (Fig 3a, c)",
    "halted-short": "came to rest for 2 s with a target in view, too far to gather it, while "
    "an obstacle sensor also read (Fig 3b)",
    "target-collision": "collided with an obstacle while its target sensors saw a target "
    "within 0.5 m (Fig 3d)",
    "never-settled": "sensed a target but neither gathered one nor halted short (not in the "
    "paper: hovering near a target without coming to rest)",
}


def wheel_speeds(episode: Episode, robot: Robot) -> F64:
    """Left and right wheel speeds over each step, recovered from the poses, (N - 1, 2)."""
    p = episode.poses
    dtheta = np.diff(p[:, 2])
    chord = np.hypot(np.diff(p[:, 0]), np.diff(p[:, 1]))
    heading = p[:-1, 2] + 0.5 * dtheta
    forward = np.sign(np.cos(heading) * np.diff(p[:, 0]) + np.sin(heading) * np.diff(p[:, 1]))
    half = 0.5 * dtheta
    sine = np.sin(half)
    turning = np.abs(half) > 1e-12
    arc = chord * np.divide(half, sine, out=np.ones_like(half), where=turning)
    v = forward * arc / DT
    w = dtheta / DT
    axle = 0.5 * robot.config.wheel_base
    return np.stack([v - w * axle, v + w * axle], axis=1)


def rest_mask(episode: Episode, robot: Robot) -> NDArray[np.bool_]:
    """Whether the robot has been at rest for REST_TIME at each step, by the engine's clock.

    Uses the clock the engine recorded; for an episode without one (built by hand), replays
    the engine's rule over the poses.
    """
    if episode.rest_time is not None and len(episode.rest_time) == len(episode.poses) - 1:
        return episode.rest_time >= REST_TIME - 1e-9
    slow = np.max(np.abs(wheel_speeds(episode, robot)), axis=1) < REST_SPEED
    front = np.stack(robot.front(episode.poses), axis=1)
    anchor, rest = front[:1], np.zeros(1)
    out = np.zeros(len(slow), dtype=bool)
    for k in range(len(slow)):
        anchor, rest = rest_update(slow[k : k + 1], front[k + 1 : k + 2], anchor, rest, DT)
        out[k] = rest[0] >= REST_TIME - 1e-9
    return out


def sight_blocked(world_cfg, a: tuple[float, float], b: tuple[float, float]) -> bool:
    """Whether an obstacle (not a wall) cuts the straight line from a to b."""
    ax, ay = a
    bx, by = b
    for ob in world_cfg.obstacles:
        if isinstance(ob, DiscObstacle):
            if point_segment_distance(ob.x, ob.y, ax, ay, bx, by) < ob.radius:
                return True
        elif isinstance(ob, SegmentObstacle):
            if _segments_cross((ax, ay, bx, by), (*ob.start, *ob.end)):
                return True
        elif isinstance(ob, PolygonObstacle):
            pts = ob.points
            if any(
                _segments_cross((ax, ay, bx, by), (*pts[i], *pts[(i + 1) % len(pts)]))
                for i in range(len(pts))
            ):
                return True
    return False


def _segments_cross(s: tuple[float, ...], t: tuple[float, ...]) -> bool:
    def orient(px: float, py: float, qx: float, qy: float, rx: float, ry: float) -> float:
        return (qx - px) * (ry - py) - (qy - py) * (rx - px)

    d1 = orient(t[0], t[1], t[2], t[3], s[0], s[1])
    d2 = orient(t[0], t[1], t[2], t[3], s[2], s[3])
    d3 = orient(s[0], s[1], s[2], s[3], t[0], t[1])
    d4 = orient(s[0], s[1], s[2], s[3], t[2], t[3])
    return d1 * d2 < 0 and d3 * d4 < 0


@dataclass(frozen=True)
class Failure:
    """One failure found in an episode, with when and where it showed."""

    kind: str
    time: float
    detail: str


def classify(episode: Episode, robot: Robot) -> list[Failure]:
    """The Fig 3 failures an episode shows (none for a clean run)."""
    found: list[Failure] = []
    target_cols = np.flatnonzero(robot.kind == TARGET)
    sensed = episode.readings[:, target_cols].max(axis=1) > 0 if target_cols.size else None
    gathered = episode.metrics["gathered"]
    if gathered == 0 and sensed is not None and not sensed.any():
        cover = episode.metrics["coverage"]
        found.append(
            Failure(
                "unexplored",
                episode.metrics["seconds"],
                f"never sensed a target; covered {cover:.0%} of the arena",
            )
        )
    halt = _premature_halt(episode, robot, sensed)
    if halt is not None:
        found.append(halt)
    hit = _target_collision(episode, robot, sensed)
    if hit is not None:
        found.append(hit)
    if gathered == 0 and sensed is not None and sensed.any() and halt is None:
        found.append(
            Failure(
                "never-settled",
                episode.metrics["seconds"],
                "sensed a target but never came to rest near it",
            )
        )
    return found


def _premature_halt(episode: Episode, robot: Robot, sensed: F64 | None) -> Failure | None:
    if sensed is None or not len(episode.readings):
        return None
    obstacle_cols = np.flatnonzero(robot.kind != TARGET)
    seen = episode.readings[:, obstacle_cols].max(axis=1) > 0
    rest = rest_mask(episode, robot) & seen
    need = round((HALT_SECONDS - REST_TIME) / DT)
    run = 0
    cfg = episode.world.config
    for k in range(len(rest)):
        run = run + 1 if rest[k] and sensed[k] else 0
        if run != need:
            continue
        pose = episode.poses[k + 1]
        fx, fy = robot.front(pose)
        gaps = [(np.hypot(t.x - fx, t.y - fy) - t.radius, t) for t in _present_targets(episode, k)]
        if not gaps:
            continue
        gap, tgt = min(gaps, key=lambda g: g[0])
        if gap > GATHER_DISTANCE:
            between = sight_blocked(cfg, (float(fx), float(fy)), (tgt.x, tgt.y))
            where = "an obstacle on the line of sight" if between else "an obstacle in view"
            detail = f"at rest {gap:.2f} m from a target's edge, {where}"
            return Failure("halted-short", (k + 1) * DT, detail)
    return None


def _present_targets(episode: Episode, step: int) -> list:
    """Targets still in the world at a step (static positions; gathered ones removed)."""
    time = (step + 1) * DT
    gone = {e.index for e in episode.events_of("gather") if e.time <= time}
    return [t for j, t in enumerate(episode.world.config.targets) if j not in gone]


def _target_collision(episode: Episode, robot: Robot, sensed: F64 | None) -> Failure | None:
    if sensed is None:
        return None
    for e in episode.events_of("collision"):
        k = min(round(e.time / DT), len(episode.poses) - 1)
        if not sensed[max(k - 2, 0)]:
            continue
        cx, cy = robot.body_centre(episode.poses[k])
        near = [
            np.hypot(t.x - cx, t.y - cy) - t.radius - robot.config.body_radius
            for t in _present_targets(episode, max(k - 1, 0))
        ]
        if near and min(near) < TARGET_NEAR_COLLISION:
            return Failure(
                "target-collision", e.time, f"hit an obstacle {min(near):.2f} m from a target"
            )
    return None
