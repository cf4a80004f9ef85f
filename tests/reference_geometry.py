"""The numpy reference (oracle) for the compiled kernels: geometry, sensors, motion, kinematics.

This is the simulator's physics as it was written before it was compiled (readable, vectorised
numpy over padded batch arrays), kept for the tests only: the compiled engine must agree with
it to 1e-9. It uses huntgather's data classes (Scene, Robot, DiscArrays) but none of its
physics.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from huntgather.sim.moving import BOUNCE, WAYPOINTS, DiscArrays
from huntgather.sim.robot import DT, OBSTACLE, PRESENCE, TARGET, Robot
from huntgather.sim.scene import Scene

Array = NDArray[np.float64]
F64 = NDArray[np.float64]


# ====================================================================== plane geometry
def wrap_angle(angle: Array | float) -> Array:
    """Wrap angles to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def point_segment_distance(
    px: Array, py: Array, ax: Array, ay: Array, bx: Array, by: Array
) -> Array:
    """Distance from points to segments a-b (segments of non-zero length)."""
    ex, ey = bx - ax, by - ay
    t = ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey)
    t = np.clip(t, 0.0, 1.0)
    return np.hypot(ax + t * ex - px, ay + t * ey - py)


def sector_disc_distance(
    px: Array, py: Array, phi: Array, half: Array, cx: Array, cy: Array, r: Array
) -> Array:
    """Distance from a sector's apex to the closest point of a disc inside the sector.

    The sector is the infinite wedge with apex p, axis angle phi and half-angle half
    (at most pi/2, so that the wedge is convex). Returns 0 when the apex lies in the disc and
    inf when the disc does not meet the wedge.

    Why it works: if the disc's nearest point lies inside the wedge it is the answer; otherwise
    the wedge constraint is active and the closest point of the (convex) intersection lies on
    one of the two boundary rays, where it is the ray's entry into the disc.
    """
    rx, ry = cx - px, cy - py
    dist = np.hypot(rx, ry)
    off_axis = np.abs(wrap_angle(np.arctan2(ry, rx) - phi))
    best = np.where(off_axis <= half, dist - r, np.inf)
    r2 = r * r
    for side in (-1.0, 1.0):
        ang = phi + side * half
        ux, uy = np.cos(ang), np.sin(ang)
        along = rx * ux + ry * uy
        h2 = dist * dist - along * along
        hit = (along > 0.0) & (h2 <= r2)
        entry = along - np.sqrt(np.maximum(r2 - h2, 0.0))
        best = np.minimum(best, np.where(hit, entry, np.inf))
    return np.where(dist <= r, 0.0, best)


def _clip_halfplane(t0: Array, t1: Array, const: Array, slope: Array) -> tuple[Array, Array]:
    """Restrict the parameter interval [t0, t1] to where const + slope * t >= 0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        root = -const / slope
    t0 = np.where(slope > 0.0, np.maximum(t0, root), t0)
    t1 = np.where(slope < 0.0, np.minimum(t1, root), t1)
    t1 = np.where((slope == 0.0) & (const < 0.0), -1.0, t1)  # empty (t0 >= 0), no inf * 0
    return t0, t1


def sector_segment_distance(
    px: Array, py: Array, phi: Array, half: Array, ax: Array, ay: Array, bx: Array, by: Array
) -> Array:
    """Distance from a sector's apex to the closest point of a segment inside the sector.

    The wedge (half-angle at most pi/2) is the intersection of two half-planes through the
    apex; clipping the segment's parameter range by both leaves the part inside, whose closest
    point to the apex is the clamped projection. Returns inf when no part is inside.
    """
    ex, ey = bx - ax, by - ay
    qx, qy = ax - px, ay - py
    t0 = np.zeros(np.broadcast(px, ax, phi).shape)
    t1 = np.ones_like(t0)
    for side in (-1.0, 1.0):
        ang = phi + side * half
        ux, uy = np.cos(ang), np.sin(ang)
        # Inside the wedge means left of the right ray and right of the left ray.
        const = side * (qx * uy - qy * ux)
        slope = side * (ex * uy - ey * ux)
        t0, t1 = _clip_halfplane(t0, t1, const, slope)
    length2 = ex * ex + ey * ey
    inside = t0 <= t1
    t = np.clip(-(qx * ex + qy * ey) / length2, t0, np.where(inside, t1, t0))
    d = np.hypot(qx + t * ex, qy + t * ey)
    return np.where(inside, d, np.inf)


def inside_convex(
    px: Array, py: Array, vx: Array, vy: Array, ex: Array, ey: Array, valid: NDArray[np.bool_]
) -> Array:
    """Whether points lie inside convex counter-clockwise polygons.

    Args:
        px, py: points, shape (..., 1) against polygons of shape (..., V).
        vx, vy: vertices, padded to V along the last axis; padding repeats the first vertex.
        ex, ey: edge vectors from each vertex to the next.
        valid: which vertices are real.
    """
    cross = ex * (py - vy) - ey * (px - vx)
    return np.all((cross >= 0.0) | ~valid, axis=-1)


# ====================================================================== moving discs
def fold(u: NDArray[np.float64], low: NDArray[np.float64], high: NDArray[np.float64]) -> NDArray:
    """Reflect free motion u into [low, high], as a ball bouncing between two walls."""
    span = np.maximum(high - low, 1e-12)
    w = np.mod(u - low, 2.0 * span)
    return low + np.where(w <= span, w, 2.0 * span - w)


def positions(
    d: DiscArrays, t: float, width: NDArray[np.float64], height: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Disc centres at time t, for arenas of the given widths and heights (B,)."""
    if not d.dynamic:
        return d.x0, d.y0
    w, h = width[:, None], height[:, None]
    bx = fold(d.x0 + d.vx * t, d.r, w - d.r)
    by = fold(d.y0 + d.vy * t, d.r, h - d.r)
    x = np.where(d.kind == BOUNCE, bx, d.x0)
    y = np.where(d.kind == BOUNCE, by, d.y0)
    if np.any(d.kind == WAYPOINTS):
        wx, wy = _along_loop(d, t)
        x = np.where(d.kind == WAYPOINTS, wx, x)
        y = np.where(d.kind == WAYPOINTS, wy, y)
    return x, y


def _along_loop(d: DiscArrays, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    total = np.maximum(d.wp_cum[..., -1], 1e-12)
    s = np.mod(d.speed * t, total)
    # Index of the leg each disc is on: the last waypoint whose cumulative length <= s.
    k = np.sum(d.wp_cum[..., 1:-1] <= s[..., None], axis=-1)
    b, n = np.indices(k.shape)
    start, nxt = d.wp[b, n, k], d.wp[b, n, (k + 1) % d.wp.shape[-2]]
    c0, c1 = d.wp_cum[b, n, k], d.wp_cum[b, n, k + 1]
    frac = np.where(c1 > c0, (s - c0) / np.maximum(c1 - c0, 1e-12), 0.0)
    return (
        start[..., 0] + frac * (nxt[..., 0] - start[..., 0]),
        start[..., 1] + frac * (nxt[..., 1] - start[..., 1]),
    )


# ====================================================================== motors and kinematics
def wheel_targets(robot: Robot, motors: F64) -> F64:
    """Wheel speeds (m/s) commanded by motor values (..., 2): linear, clipped to [-1, 1]."""
    return robot.config.max_wheel_speed * np.clip(motors, -1.0, 1.0)


def motor_response(robot: Robot, wheels: F64, motors: F64, dt: float = DT) -> F64:
    """Wheel speeds over the next step, given the current ones and the motor command.

    `ideal` motors follow the command at once. `first_order` motors follow it through a lag
    with time constant tau, discretised exactly for a command held over the step.
    """
    target = wheel_targets(robot, motors)
    if robot.config.motor.model == "ideal":
        return target
    alpha = 1.0 - np.exp(-dt / robot.config.motor.tau)
    return wheels + alpha * (target - wheels)


def integrate(pose: F64, left: F64, right: F64, wheel_base: float, dt: float) -> F64:
    """Move poses (..., 3) for dt seconds with constant wheel speeds: an exact arc.

    The chord of a circular arc of turn w*dt has length v*dt*sinc(w*dt/2) and points along the
    mean heading, which is exact for any turn rate, including none (a straight line) and a spin
    on the spot (v = 0).
    """
    v = 0.5 * (left + right)
    w = (right - left) / wheel_base
    half = 0.5 * w * dt
    chord = v * dt * np.sinc(half / np.pi)
    mid = pose[..., 2] + half
    out = np.empty(np.broadcast_shapes(pose.shape, (*np.shape(v), 3)))
    out[..., 0] = pose[..., 0] + chord * np.cos(mid)
    out[..., 1] = pose[..., 1] + chord * np.sin(mid)
    out[..., 2] = pose[..., 2] + w * dt
    return out


# ====================================================================== sensors
def mount_frame(robot: Robot, pose: F64) -> tuple[F64, F64, F64]:
    """World positions and beam axes of every sensor, each (B, S), for poses (B, 3)."""
    c, s = np.cos(pose[:, 2:3]), np.sin(pose[:, 2:3])
    m = robot.mount
    mx = pose[:, 0:1] + c * m[:, 0] - s * m[:, 1]
    my = pose[:, 1:2] + s * m[:, 0] + c * m[:, 1]
    return mx, my, pose[:, 2:3] + robot.direction


def walled_segments(scene: Scene) -> tuple[F64, NDArray[np.bool_]]:
    """The scene's segments with a walled arena's four boundary walls put in front, (B, 4 + G, 4),
    and which are real: the oracle tests walls as segments, where the kernels test the box."""
    b = scene.size
    w, h = scene.width, scene.height
    z = np.zeros(b)
    walls = np.stack(
        [
            np.stack([z, z, w, z], axis=-1),
            np.stack([w, z, w, h], axis=-1),
            np.stack([w, h, z, h], axis=-1),
            np.stack([z, h, z, z], axis=-1),
        ],
        axis=1,
    )
    seg = np.concatenate([walls, scene.seg], axis=1)
    on = np.concatenate([np.repeat(scene.walls[:, None], 4, axis=1), scene.seg_on], axis=1)
    return seg, on


def obstacle_distance(scene: Scene, px: F64, py: F64, phi: F64, half: F64, t: float) -> F64:
    """Distance to the closest obstacle or wall inside each sector; inputs and output (B, K)."""
    ax, ay, az = px[..., None], py[..., None], phi[..., None]
    h = half[..., None]
    dx, dy = positions(scene.discs, t, scene.width, scene.height)
    d = sector_disc_distance(ax, ay, az, h, dx[:, None], dy[:, None], scene.discs.r[:, None])
    best = np.min(np.where(scene.discs.on[:, None], d, np.inf), axis=-1)
    seg, seg_on = walled_segments(scene)
    seg = seg[:, None]
    ds = sector_segment_distance(ax, ay, az, h, seg[..., 0], seg[..., 1], seg[..., 2], seg[..., 3])
    best = np.minimum(best, np.min(np.where(seg_on[:, None], ds, np.inf), axis=-1))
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
    tx, ty = positions(targets, t, scene.width, scene.height)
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
