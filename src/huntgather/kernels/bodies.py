"""The robot's body against the world: overlap (collisions), gaps to targets, rest, coverage.

SPEC "The world": collisions are not resolved, only detected (the body disc overlapping an
obstacle or wall); a target is gathered when the robot has rested with the front of its body
close to it, or on contact; coverage counts the arena cells whose centres the body has covered.
A world is seen through its WorldRow (layout.WorldRow).
"""

from __future__ import annotations

import math

import numpy as np

from huntgather.kernels.constants import (
    BODY_CLEARANCE,
    BODY_X,
    BODY_Y,
    CLEARANCE,
    COVERAGE_CELL,
    REST_RADIUS,
    SCAN_X,
    SCAN_Y,
    VISITED,
    W_DISCS,
    W_POLYS,
    W_SEGS,
    W_WALLS,
)
from huntgather.kernels.jit import helper, inlined, kernel
from huntgather.kernels.layout import WorldRow
from huntgather.kernels.sectors import inside_polygon

INF = math.inf


@helper
def box_overlaps(cx: float, cy: float, rb: float, width: float, height: float) -> bool:
    """Whether a disc (centre c, radius rb) overlaps the boundary walls of a width x height arena.

    That is, it comes closer than rb to the boundary, from inside or (driven through) outside.
    """
    ox, oy = max(max(-cx, cx - width), 0.0), max(max(-cy, cy - height), 0.0)
    if ox > 0.0 or oy > 0.0:
        return ox * ox + oy * oy < rb * rb
    return min(min(cx, width - cx), min(cy, height - cy)) < rb  # (two arguments: compiled once)


@helper
def disc_overlaps(
    cx: float, cy: float, rb: float, xs: np.ndarray, ys: np.ndarray, rs: np.ndarray, n: int
) -> tuple[bool, float]:
    """Whether a body disc overlaps one of the first n discs, and its clearance.

    The body has centre c and radius rb; the discs centres xs, ys and radii rs. The clearance is how
    far the centre is from touching the closest (negative when it overlaps one).
    """
    hit, clearance = False, INF
    for j in range(n):
        reach = rs[j] + rb
        ox, oy = xs[j] - cx, ys[j] - cy
        d2 = ox * ox + oy * oy
        hit |= d2 < reach * reach
        clearance = min(clearance, math.sqrt(d2) - reach)
    return hit, clearance


@inlined
def body_overlaps(
    sf: np.ndarray, cx: float, cy: float, rb: float, row: WorldRow, keep: bool
) -> bool:
    """Whether a body disc (centre c, radius rb) overlaps any obstacle or wall of a world.

    The discs are looked at only when the centre has moved as far as the clearance found at
    the last look (sf columns BODY_X, BODY_Y, BODY_CLEARANCE, recorded at every look) since
    then, or always when keep is False (the discs may have moved): closer than that, none can
    overlap the body, so the answer is the same as looking, only cheaper.
    """
    hit = row.wi[W_WALLS] != 0 and box_overlaps(cx, cy, rb, row.width, row.height)
    ox, oy = cx - sf[BODY_X], cy - sf[BODY_Y]
    margin = sf[BODY_CLEARANCE] - 1e-9
    if not (keep and margin > 0.0 and ox * ox + oy * oy < margin * margin):
        near, clearance = disc_overlaps(cx, cy, rb, row.dxs, row.dys, row.dr, row.wi[W_DISCS])
        hit |= near
        sf[BODY_X], sf[BODY_Y], sf[BODY_CLEARANCE] = cx, cy, clearance
    seg = row.seg
    for g in range(row.wi[W_SEGS]):
        ax, ay, bx, by = seg[g, 0], seg[g, 1], seg[g, 2], seg[g, 3]
        if max(ax, bx) < cx - rb or min(ax, bx) > cx + rb:
            continue
        if max(ay, by) < cy - rb or min(ay, by) > cy + rb:
            continue
        ex, ey = bx - ax, by - ay
        t = min(max(((cx - ax) * ex + (cy - ay) * ey) / (ex * ex + ey * ey), 0.0), 1.0)
        hx, hy = ax + t * ex - cx, ay + t * ey - cy
        hit |= hx * hx + hy * hy < rb * rb
    for p in range(row.wi[W_POLYS]):
        hit = hit or inside_polygon(row.poly, row.poly_c, p, cx, cy)
    return hit


@helper
def nearest_gap(
    px: float, py: float, shrink: float, xs: np.ndarray, ys: np.ndarray, rs: np.ndarray,
    present: np.ndarray, n: int,
) -> tuple[float, int]:  # fmt: skip
    """The smallest gap from point p to the edge of a present target, less shrink, and its index.

    The targets are the first n (centres xs, ys, radii rs) whose present flag is set.

    Returns (inf, 0) when none is present; ties go to the lowest index.
    """
    best, best_j = INF, 0
    for j in range(n):
        if present[j]:
            ox, oy = xs[j] - px, ys[j] - py
            gap = math.sqrt(ox * ox + oy * oy) - rs[j] - shrink
            if gap < best:
                best, best_j = gap, j
    return best, best_j


@helper
def rest_step(
    slow: bool, fx: float, fy: float, ax: float, ay: float, rest: float, dt: float
) -> tuple[float, float, float]:
    """One step of the at-rest clock: the new anchor point and the time at rest so far.

    A robot rests over a step if both wheels are slower than REST_SPEED, or if its front (f) is
    still within REST_RADIUS of the anchor (a), the point where it last was slow or settled.
    """
    ox, oy = fx - ax, fy - ay
    moved = ox * ox + oy * oy > REST_RADIUS * REST_RADIUS
    reset = not slow and moved
    if slow or reset:
        ax, ay = fx, fy
    return ax, ay, 0.0 if reset else rest + dt


@kernel
def rest_steps(
    slow: np.ndarray, front: np.ndarray, anchor: np.ndarray, rest: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """`rest_step` for arrays: slow (n,), front and anchor (n, 2), rest (n,); new arrays."""
    new_anchor, new_rest = np.empty_like(anchor), np.empty_like(rest)
    for i in range(slow.shape[0]):
        new_anchor[i, 0], new_anchor[i, 1], new_rest[i] = rest_step(
            slow[i], front[i, 0], front[i, 1], anchor[i, 0], anchor[i, 1], rest[i], dt
        )
    return new_anchor, new_rest


@helper
def mark_coverage(
    visited: np.ndarray, cells_x: int, cells_y: int, cx: float, cy: float, rb: float, reach: int
) -> tuple[int, float]:
    """Mark the cells (visited, (nx, ny)) whose centres lie within the body.

    Returns how many cells are new, and the clearance: how far the body centre can move before
    the centre of a cell not yet marked could come within the body (a lower bound).
    """
    i0 = math.floor(cx / COVERAGE_CELL)
    j0 = math.floor(cy / COVERAGE_CELL)
    new = 0
    # Cells beyond the block looked at are at least this far from the body's edge.
    clearance = (reach + 0.5) * COVERAGE_CELL - rb
    nearest = INF  # the squared distance to the closest centre of a cell left unmarked
    for i in range(max(i0 - reach, 0), min(i0 + reach + 1, cells_x)):
        ox = (i + 0.5) * COVERAGE_CELL - cx
        if abs(ox) > rb:
            clearance = min(clearance, abs(ox) - rb)
            continue
        for j in range(max(j0 - reach, 0), min(j0 + reach + 1, cells_y)):
            if visited[i, j]:
                continue
            oy = (j + 0.5) * COVERAGE_CELL - cy
            d2 = ox * ox + oy * oy
            if d2 <= rb * rb:
                visited[i, j] = True
                new += 1
            else:
                nearest = min(nearest, d2)
    return new, min(clearance, math.sqrt(nearest) - rb)


@inlined
def cover(
    sf: np.ndarray, si: np.ndarray, visited: np.ndarray, cells_x: int, cells_y: int, cx: float,
    cy: float, rb: float, reach: int,
) -> None:  # fmt: skip
    """Mark the cells under a body centred at c, unless it cannot have reached a new one.

    The last look recorded its centre and clearance (sf columns SCAN_X, SCAN_Y, CLEARANCE);
    while the centre stays closer than the clearance to that point, no unmarked cell can have
    come under the body, so there is nothing to look at. The result is the same as looking at
    every step, only cheaper.
    """
    ox, oy = cx - sf[SCAN_X], cy - sf[SCAN_Y]
    margin = sf[CLEARANCE] - 1e-9
    if margin > 0.0 and ox * ox + oy * oy < margin * margin:
        return
    new, clearance = mark_coverage(visited, cells_x, cells_y, cx, cy, rb, reach)
    si[VISITED] += new
    sf[SCAN_X], sf[SCAN_Y], sf[CLEARANCE] = cx, cy, clearance
