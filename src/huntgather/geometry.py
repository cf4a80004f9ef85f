"""Vectorised plane geometry shared by the sensors and the collision checks.

Every function takes x and y components as separate, broadcastable numpy arrays, so that one
call serves one robot or a batch of many robots against padded object arrays.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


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
