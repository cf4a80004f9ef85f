"""Proximity sensors: the closest object of a sensor's kind inside its sector (SPEC "Sensors").

A reading is 1 - d/range for the distance d from the mount point to the closest point of any
object of the sensor's kind inside the beam, and 0 when nothing is inside. Target sensors are
not occluded by obstacles; a mount point inside an object (or beyond a boundary wall) reads 1.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from huntgather.geometry import inside_convex, sector_disc_distance, sector_segment_distance
from huntgather.motion import DiscArrays
from huntgather.robot import OBSTACLE, PRESENCE, TARGET, Robot
from huntgather.scene import Scene

F64 = NDArray[np.float64]


def mount_frame(robot: Robot, pose: F64) -> tuple[F64, F64, F64]:
    """World positions and beam axes of every sensor, each (B, S), for poses (B, 3)."""
    c, s = np.cos(pose[:, 2:3]), np.sin(pose[:, 2:3])
    m = robot.mount
    mx = pose[:, 0:1] + c * m[:, 0] - s * m[:, 1]
    my = pose[:, 1:2] + s * m[:, 0] + c * m[:, 1]
    return mx, my, pose[:, 2:3] + robot.direction


def obstacle_distance(scene: Scene, px: F64, py: F64, phi: F64, half: F64, t: float) -> F64:
    """Distance to the closest obstacle or wall inside each sector; inputs and output (B, K)."""
    ax, ay, az = px[..., None], py[..., None], phi[..., None]
    h = half[..., None]
    dx, dy = scene.discs.positions(t, scene.width, scene.height)
    d = sector_disc_distance(ax, ay, az, h, dx[:, None], dy[:, None], scene.discs.r[:, None])
    best = np.min(np.where(scene.discs.on[:, None], d, np.inf), axis=-1)
    seg = scene.seg[:, None]
    ds = sector_segment_distance(ax, ay, az, h, seg[..., 0], seg[..., 1], seg[..., 2], seg[..., 3])
    best = np.minimum(best, np.min(np.where(scene.seg_on[:, None], ds, np.inf), axis=-1))
    ex, ey = scene.poly_edges
    inside = inside_convex(
        ax[..., None],
        ay[..., None],
        scene.poly_x[:, None],
        scene.poly_y[:, None],
        ex[:, None],
        ey[:, None],
        scene.poly_v[:, None],
    )
    inside_any = np.any(inside & scene.poly_on[:, None], axis=-1)
    # Beyond a boundary wall is inside the wall, as far as a sensor is concerned.
    w, h = scene.width[:, None], scene.height[:, None]
    outside = scene.walls[:, None] & ((px < 0) | (py < 0) | (px > w) | (py > h))
    return np.where(inside_any | outside, 0.0, best)


def target_distance(
    scene: Scene,
    px: F64,
    py: F64,
    phi: F64,
    half: F64,
    t: float,
    targets: DiscArrays,
    present: NDArray[np.bool_],
) -> F64:
    """Distance to the closest present target inside each sector; inputs and output (B, K)."""
    tx, ty = targets.positions(t, scene.width, scene.height)
    d = sector_disc_distance(
        px[..., None],
        py[..., None],
        phi[..., None],
        half[..., None],
        tx[:, None],
        ty[:, None],
        targets.r[:, None],
    )
    return np.min(np.where(present[:, None], d, np.inf), axis=-1)


def sensor_distances(
    scene: Scene,
    robot: Robot,
    pose: F64,
    t: float = 0.0,
    targets: DiscArrays | None = None,
    present: NDArray[np.bool_] | None = None,
) -> F64:
    """Distance seen by every sensor (inf when nothing is in its sector), (B, S).

    targets and present default to the scene's own targets, all present.
    """
    targets = scene.targets if targets is None else targets
    present = targets.on if present is None else present
    mx, my, phi = mount_frame(robot, pose)
    half = np.broadcast_to(robot.half_beam, phi.shape)
    out = np.full(phi.shape, np.inf)
    kind = robot.kind
    for k, fn in ((OBSTACLE, obstacle_distance), (TARGET, target_distance)):
        idx = np.flatnonzero(kind == k)
        if idx.size == 0:
            continue
        args = (scene, mx[:, idx], my[:, idx], phi[:, idx], half[:, idx], t)
        out[:, idx] = fn(*args, targets, present) if k == TARGET else fn(*args)
    return out


def readings_from_distances(robot: Robot, dist: F64) -> F64:
    """Turn distances into readings: proximity 1 - d/range, or presence 0/1."""
    rng = robot.range
    seen = dist <= rng
    proximity = np.where(seen, 1.0 - np.minimum(dist, rng) / rng, 0.0)
    return np.where(robot.output == PRESENCE, seen.astype(float), proximity)


def noisy(
    readings: F64, reliability: F64, rngs: list[np.random.Generator], rows: NDArray[np.intp]
) -> F64:
    """Flip presence readings with probability 1 - reliability, one draw per sensor per frame.

    Only the rows (worlds) listed are drawn for, each from its own generator, so that a world's
    noise does not depend on which other worlds share its batch.
    """
    if np.all(reliability >= 1.0):
        return readings
    out = readings.copy()
    for b in rows:
        flip = rngs[b].random(readings.shape[1]) >= reliability
        out[b] = np.where(flip, 1.0 - out[b], out[b])
    return out
