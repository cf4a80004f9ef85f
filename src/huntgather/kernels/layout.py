"""The kernels' data layout: a few plain arrays per batch, and how to build them.

Compiled code is fastest, and compiles fastest, when it handles few arrays: every array a
function receives is a handful of machine words, and every view or copy of one touches a
reference count. So the per-world facts, the per-robot state, the sensors and the body are
packed into small tables with named columns (huntgather.kernels.constants), and the named
tuples below only carry them between Python and the top-level kernels, which unpack them once.
Axis 0 of every per-world array is the world (the robot) in the batch.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numpy.typing import NDArray

from huntgather.kernels import constants as k

if TYPE_CHECKING:
    from huntgather.config import SensorConfig
    from huntgather.motion import DiscArrays
    from huntgather.robot import Robot
    from huntgather.scene import Scene

F64 = NDArray[np.float64]
I64 = NDArray[np.int64]
Bool = NDArray[np.bool_]
#: How many segments a walled world's list begins with: its boundary walls (`boundary_walls`).
WALLS = 4


def boundary_walls(width: float, height: float) -> list[tuple[float, float, float, float]]:
    """An arena's boundary walls as segments (ax, ay, bx, by), which a walled world's segments
    begin with. The kernels leave them out and test the arena's box instead
    (sectors.box_distance)."""
    return [
        (0.0, 0.0, width, 0.0), (width, 0.0, width, height), (width, height, 0.0, height),
        (0.0, height, 0.0, 0.0),
    ]  # fmt: skip


class WorldArrays(NamedTuple):
    """What does not move, for B worlds."""

    wf: F64  # (B, 2): arena width, height
    wi: I64  # (B, N_WORLD_INTS): counts and rules, columns W_*
    seg: F64  # (B, G, 4): ax, ay, bx, by; segment obstacles and polygon edges (not walls)
    poly: F64  # (B, P, V, 4): vertex x, y and the edge to the next vertex, counter-clockwise
    poly_c: F64  # (B, P, 4): a circle around each polygon (x, y, radius), vertex count


class DiscSet(NamedTuple):
    """Discs (obstacles or targets) of B worlds, padded to N; see motion.DiscArrays."""

    x0: F64
    y0: F64
    r: F64
    kind: NDArray[np.int8]
    vx: F64
    vy: F64
    wp: F64
    cum: F64
    speed: F64


class WorldRow(NamedTuple):
    """One robot's world, as the hot loops see it: its rows of the batch arrays, and where its
    discs and targets are now."""

    dxs: F64  # (N,) disc centres now
    dys: F64
    dr: F64  # (N,) disc radii
    txs: F64  # (T,) target centres now
    tys: F64
    tr: F64  # (T,) target radii
    present: Bool  # (T,) which targets are still there
    seg: F64  # (G, 4)
    poly: F64  # (P, V, 4)
    poly_c: F64  # (P, 4)
    wi: I64  # (N_WORLD_INTS,) counts and rules
    width: float
    height: float


class State(NamedTuple):
    """Everything a step changes, for B robots; the kernels update it in place."""

    sf: F64  # (B, N_FLOAT_STATE): pose, wheels, clocks, distance; columns X, Y, TH, ...
    si: I64  # (B, N_INT_STATE): contact, counters, done, end step; columns IN_CONTACT, ...
    present: Bool  # (B, T): which targets are still there
    visited: Bool  # (B, nx, ny): coverage cells


def world_arrays(scene: Scene) -> WorldArrays:
    """Pack a scene's static geometry, object counts and rules."""
    b, p, _ = scene.poly_x.shape
    ex, ey = scene.poly_edges
    poly = np.stack([scene.poly_x, scene.poly_y, ex, ey], axis=-1)
    poly_c = np.zeros((b, p, 4))
    poly_c[..., 2] = -1.0
    n_vert = scene.poly_v.sum(axis=-1)
    for i, j in zip(*np.nonzero(scene.poly_on), strict=True):
        n = n_vert[i, j]
        xs, ys = scene.poly_x[i, j, :n], scene.poly_y[i, j, :n]
        cx, cy = float(xs.mean()), float(ys.mean())
        rad = float(np.max(np.hypot(xs - cx, ys - cy)))
        poly_c[i, j] = cx, cy, rad * (1.0 + 1e-9) + 1e-12, n
    cfgs = [w.config for w in scene.worlds]
    wi = np.zeros((b, k.N_WORLD_INTS), dtype=np.int64)
    wi[:, k.W_WALLS] = scene.walls
    wi[:, k.W_SEGS] = scene.seg_on.sum(axis=1) - WALLS * scene.walls
    wi[:, k.W_POLYS] = scene.poly_on.sum(axis=1)
    wi[:, k.W_DISCS] = scene.discs.on.sum(axis=1)
    wi[:, k.W_TARGETS] = scene.targets.on.sum(axis=1)
    wi[:, k.W_CELLS_X] = np.ceil(scene.width / k.COVERAGE_CELL - k.EPS)
    wi[:, k.W_CELLS_Y] = np.ceil(scene.height / k.COVERAGE_CELL - k.EPS)
    wi[:, k.W_END_ON_COLLISION] = [c.end_on_collision for c in cfgs]
    wi[:, k.W_TOUCH] = [c.gather == "touch" for c in cfgs]
    wi[:, k.W_REPLACE] = [c.on_gather == "replace" for c in cfgs]
    wi[:, k.W_DISCS_MOVE] = moving(scene.discs)
    wi[:, k.W_TARGETS_MOVE] = moving(scene.targets)
    return WorldArrays(
        wf=np.stack([scene.width, scene.height], axis=1),
        wi=wi,
        seg=inner_segments(scene),
        poly=poly,
        poly_c=poly_c,
    )


def inner_segments(scene: Scene) -> F64:
    """The scene's segments less the boundary walls, which lead a walled world's list: the
    kernels treat the walls as the arena's box, which is cheaper than four segments."""
    seg = np.array(scene.seg)
    walled = np.asarray(scene.walls, dtype=bool)
    if walled.any():  # then every world has room for the four walls
        seg[walled, : seg.shape[1] - WALLS] = scene.seg[walled, WALLS:]
        seg[walled, seg.shape[1] - WALLS :] = (0.0, 0.0, 1.0, 0.0)  # padding, as the scene pads
    return seg


def moving(d: DiscArrays) -> Bool:
    """Whether any disc of each world moves, (B,)."""
    return np.any(d.on & (d.kind != k.STATIC), axis=1)


def disc_set(d: DiscArrays) -> DiscSet:
    """Pack discs; the arrays are shared, not copied, so in-place changes show through."""
    return DiscSet(d.x0, d.y0, d.r, d.kind, d.vx, d.vy, d.wp, d.wp_cum, d.speed)


def sensor_table(robot: Robot) -> F64:
    """A robot's sensors, one row each, columns S_* (robot frame)."""
    sensors = robot.config.sensors
    rows = []
    for i, s in enumerate(sensors):
        right, left = s.direction - s.beam / 2.0, s.direction + s.beam / 2.0
        lo, hi = _group_run(sensors, i)
        g_right, g_span = group_wedge([(t.direction, t.beam) for t in sensors[lo:hi]])
        slack = k.WEDGE_SLACK if g_span < math.pi - 1e-6 else math.inf
        g_left = g_right + g_span
        rows.append(
            [
                s.mount[0],
                s.mount[1],
                math.cos(right),
                math.sin(right),
                math.cos(left),
                math.sin(left),
                s.range,
                k.TARGET if s.kind == "target" else k.OBSTACLE,
                k.PRESENCE if s.output == "presence" else k.PROXIMITY,
                math.cos(g_right),
                math.sin(g_right),
                math.cos(g_left),
                math.sin(g_left),
                slack,
            ]
        )
    return np.array(rows, dtype=float).reshape(-1, k.N_SENSOR_COLUMNS)


def _group_run(sensors: Sequence[SensorConfig], i: int) -> tuple[int, int]:
    """The run of consecutive sensors around sensor i that share its mount and kind."""
    key = (sensors[i].mount, sensors[i].kind)
    lo, hi = i, i + 1
    while lo > 0 and (sensors[lo - 1].mount, sensors[lo - 1].kind) == key:
        lo -= 1
    while hi < len(sensors) and (sensors[hi].mount, sensors[hi].kind) == key:
        hi += 1
    return lo, hi


def group_wedge(beams: Sequence[tuple[float, float]]) -> tuple[float, float]:
    """The narrowest wedge holding every (direction, beam) sector: its right edge and span.

    The sensing kernel skips objects wholly outside a group's wedge (when it is convex) before
    the per-sensor tests.
    """
    best = (0.0, math.inf)
    for d, b in beams:
        start = d - b / 2.0
        span = max(((e - f / 2.0 - start) % math.tau) + f for e, f in beams)
        if span < best[1]:
            best = (start, span)
    return best


def body_table(robot: Robot, dt: float) -> F64:
    """A robot's body and drive for steps of dt seconds, entries B_*."""
    cfg = robot.config
    ideal = cfg.motor.model == "ideal"
    out = np.zeros(k.N_BODY)
    out[k.B_RADIUS] = cfg.body_radius
    out[k.B_OFFSET] = cfg.body_offset
    out[k.B_REACH] = cfg.body_offset + cfg.body_radius
    out[k.B_WHEEL_BASE] = cfg.wheel_base
    out[k.B_MAX_SPEED] = cfg.max_wheel_speed
    # First-order lag: the fraction of the gap to the command closed in one step.
    out[k.B_ALPHA] = 1.0 if ideal else 1.0 - math.exp(-dt / cfg.motor.tau)
    out[k.B_IDEAL] = ideal
    out[k.B_STENCIL] = math.ceil(cfg.body_radius / k.COVERAGE_CELL) + 1
    return out


def new_state(starts: F64, present: Bool, front: F64, grid: tuple[int, int]) -> State:
    """A fresh state: robots at their start poses, nothing counted yet.

    Args:
        starts: start poses, (B, 3).
        present: which targets are there, (B, T) (copied).
        front: the front of each body at the start, (B, 2); the first rest anchor.
        grid: coverage cells (nx, ny) to allocate per robot.
    """
    b = len(starts)
    sf = np.zeros((b, k.N_FLOAT_STATE))
    sf[:, k.X : k.TH + 1] = starts
    sf[:, k.COS], sf[:, k.SIN] = np.cos(sf[:, k.TH]), np.sin(sf[:, k.TH])
    sf[:, k.ANCHOR_X : k.ANCHOR_Y + 1] = front
    sf[:, k.FIRST_GATHER] = np.nan
    si = np.zeros((b, k.N_INT_STATE), dtype=np.int64)
    si[:, k.END_STEP] = -1
    return State(sf, si, np.array(present, dtype=bool), np.zeros((b, *grid), dtype=bool))


def coverage_grid(scene: Scene) -> tuple[int, int]:
    """Coverage cells (nx, ny) that fit the largest arena of a batch."""
    nx = int(np.ceil(np.max(scene.width) / k.COVERAGE_CELL - k.EPS))
    ny = int(np.ceil(np.max(scene.height) / k.COVERAGE_CELL - k.EPS))
    return nx, ny
