"""What one sensor's wedge sees of one object: the distance to its closest point in the wedge.

The distance is from the wedge's apex to the object's closest point inside the wedge (SPEC
"Sensors"), for discs, segments and an arena's walls.

A wedge has a half-angle of at most 90 degrees, so it is the intersection of two half-planes
and convex: it lies left of its right edge ray and right of its left one. Inside tests use cross
products with the edge rays, not angles. Every test takes a cutoff beyond which it may give up
early and return infinity.
"""

from __future__ import annotations

import math

import numpy as np

from huntgather.kernels.jit import helper, inlined

INF = math.inf


@helper
def sector_disc(
    px: float, py: float, urx: float, ury: float, ulx: float, uly: float, cx: float, cy: float,
    r: float, cut: float,
) -> float:  # fmt: skip
    """Distance from the apex p to the closest point of a disc inside the wedge.

    The wedge lies left of the right edge ray ur and right of the left edge ray ul. If the disc's
    centre direction is inside the wedge, the disc's nearest point is too; otherwise the closest
    point of the (convex) intersection lies on an edge ray, where it is the ray's entry into the
    disc. Returns 0 when the apex is in the disc, inf when nothing of it within cut is inside.
    """
    rx, ry = cx - px, cy - py
    d2 = rx * rx + ry * ry
    r2 = r * r
    if d2 <= r2:
        return 0.0
    lim = cut + r
    if d2 > lim * lim:
        return INF
    cross_r = urx * ry - ury * rx
    cross_l = ulx * ry - uly * rx
    if cross_r >= 0.0 and cross_l <= 0.0:
        return math.sqrt(d2) - r
    if cross_r < -r or cross_l > r:
        return INF  # wholly outside one of the two half-planes
    best = INF
    along = rx * urx + ry * ury
    h2 = d2 - along * along
    if along > 0.0 and h2 <= r2:
        best = along - math.sqrt(max(r2 - h2, 0.0))
    along = rx * ulx + ry * uly
    h2 = d2 - along * along
    if along > 0.0 and h2 <= r2:
        best = min(best, along - math.sqrt(max(r2 - h2, 0.0)))
    return best


@helper
def clip_to_half_plane(t0: float, t1: float, const: float, slope: float) -> tuple[float, float]:
    """The part of [t0, t1] where const + slope * t >= 0 (empty: t0 > t1)."""
    if slope > 0.0:
        return max(t0, -const / slope), t1
    if slope < 0.0:
        return t0, min(t1, -const / slope)
    return (1.0, 0.0) if const < 0.0 else (t0, t1)


@helper
def sector_segment(
    px: float, py: float, urx: float, ury: float, ulx: float, uly: float, ax: float, ay: float,
    bx: float, by: float, cut: float,
) -> float:  # fmt: skip
    """Distance from the apex p to the closest point of segment a-b inside the wedge.

    Clipping the segment's parameter range [0, 1] by the two half-planes leaves the part inside;
    its closest point to the apex is the clamped projection. Returns inf when no part is inside
    (or, cheaply, when the segment's bounding box is further than cut along x or y).
    """
    if (
        max(ax, bx) < px - cut
        or min(ax, bx) > px + cut
        or max(ay, by) < py - cut
        or min(ay, by) > py + cut
    ):
        return INF
    ex, ey = bx - ax, by - ay
    qx, qy = ax - px, ay - py
    # Left of the right edge ray, then right of the left one.
    t0, t1 = clip_to_half_plane(0.0, 1.0, qy * urx - qx * ury, ey * urx - ex * ury)
    t0, t1 = clip_to_half_plane(t0, t1, qx * uly - qy * ulx, ex * uly - ey * ulx)
    if t0 > t1:
        return INF
    t = min(max(-(qx * ex + qy * ey) / (ex * ex + ey * ey), t0), t1)
    hx, hy = qx + t * ex, qy + t * ey
    return math.sqrt(hx * hx + hy * hy)


@helper
def wall_distance(
    d: float, nx: float, ny: float, urx: float, ury: float, ulx: float, uly: float, cut: float
) -> float:
    """Distance from the apex to a wall's line, inside the wedge.

    The line is d away along the outward unit normal n. inf when it is out of sight, or (cheaply)
    when d is beyond cut.

    The closest point of the line is the foot of the normal if n is inside the wedge, else where
    the edge ray nearer to n meets it.
    """
    if d > cut:
        return INF
    if urx * ny - ury * nx >= 0.0 and ulx * ny - uly * nx <= 0.0:
        return d
    toward = max(urx * nx + ury * ny, ulx * nx + uly * ny)
    return d / toward if toward > 0.0 else INF


@inlined
def box_distance(
    px: float, py: float, urx: float, ury: float, ulx: float, uly: float, width: float,
    height: float, cut: float,
) -> float:  # fmt: skip
    """Distance from an apex inside a width x height arena to its boundary walls, inside the wedge.

    inf when none is within cut.

    The closest line of the four is the closest wall: where the wedge meets a line beyond the
    arena's box, the ray there crossed another wall first.
    """
    best = wall_distance(px, -1.0, 0.0, urx, ury, ulx, uly, cut)
    best = min(best, wall_distance(width - px, 1.0, 0.0, urx, ury, ulx, uly, min(cut, best)))
    best = min(best, wall_distance(py, 0.0, -1.0, urx, ury, ulx, uly, min(cut, best)))
    return min(best, wall_distance(height - py, 0.0, 1.0, urx, ury, ulx, uly, min(cut, best)))


@helper
def inside_polygon(poly: np.ndarray, poly_c: np.ndarray, p: int, px: float, py: float) -> bool:
    """Whether point p lies inside (or on) convex polygon p of a world (poly, poly_c rows)."""
    cx, cy, rad = poly_c[p, 0], poly_c[p, 1], poly_c[p, 2]
    if (px - cx) * (px - cx) + (py - cy) * (py - cy) > rad * rad:
        return False
    for v in range(int(poly_c[p, 3])):
        vx, vy, ex, ey = poly[p, v, 0], poly[p, v, 1], poly[p, v, 2], poly[p, v, 3]
        if ex * (py - vy) - ey * (px - vx) < 0.0:
            return False
    return True
