"""The lists of objects near a sensor, which spare its tests of the objects it cannot see.

Each sensor has a list of the discs (or targets) it may see, and these are kept from step
to step (`NearLists`), since a robot moves a few millimetres and turns a few hundredths of a
radian a step. A list is made with the cutoff widened by KEEP and the sensor's wedge widened
for a turn of up to TURN (a disc is left out only when it lies wholly beyond an edge line by
more than that allows); it then holds every object the sensor could see for as long as the
group's apex stays within KEEP / 2 of where the list was made and the heading within TURN. The
sector tests still apply the exact cutoff and wedge, so the readings are those of a fresh
list, bit for bit. A group's lists are made again when the robot has moved or turned further,
or when their objects have moved or one has gone (`forget`).

Why the widened wedge is enough (`out_of_date`). Say the apex has moved by at most h = KEEP / 2
since the making and the heading turned by at most TURN. A point q of a disc within the cutoff
of the apex p now has, against an edge line then (unit vector e0, apex p0) and now (e, p):
e x (q - p) = e0 x (q - p0) + e0 x (p0 - p) + (e - e0) x (q - p), where the last two terms are
at most h and TURN * cutoff. A disc lying more than its radius plus h + TURN * (cutoff + h)
beyond the edge line at the making therefore has no point inside the wedge within the cutoff
now. Only such discs are left out (and those too far for the cutoff), so a left-out disc could
at most have given a distance beyond the cutoff, which reads 0 either way. (The fused loop,
which keeps lists, asks for readings only; raw distances come from fresh lists.)
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from huntgather.kernels.constants import OBSTACLE, S_KIND, TARGET, WEDGE_SLACK
from huntgather.kernels.jit import helper

#: How much wider than the cutoff a kept list of nearby objects is made (m); the list serves
#: while its group's apex stays within half of this of where it was made.
KEEP = 0.1
#: How far the heading may turn (rad) from where a kept list was made before it is made again.
TURN = 0.1
#: `forget` every list, whatever its sensor's kind.
ALL = -1.0
#: `forget` the lists of the obstacle or the target sensors: their kinds as floats, as the
#: sensor table holds them (one compiled `forget` serves every kind).
OBSTACLES, TARGETS = float(OBSTACLE), float(TARGET)


class Wedge(NamedTuple):
    """A sensor's (or its group's) wedge in the world frame.

    Its apex p, right and left edge vectors, and the slack: how far beyond an edge line an object
    may lie and still count as near (`near_discs`, `near_segments`).
    """

    px: float
    py: float
    rx: float
    ry: float
    lx: float
    ly: float
    slack: float


class NearLists(NamedTuple):
    """Each sensor's list of the discs (or targets) it may see, kept over steps.

    Rows by sensor; `made` is read in the row of the group's leading sensor.
    """

    discs: np.ndarray  # (S, max(N, T), 3): the objects' centres and radii (copies, in order)
    count: np.ndarray  # type: ignore[assignment]  # (S,) int64: how many (a field: not tuple.count)
    made: np.ndarray  # (S, 4): the apex and the heading's cosine and sine when made (NaN: never)
    segments: np.ndarray  # (G,) uint64: scratch for the segments near the apex (made each step)
    keep: float  # KEEP and TURN, or 0.0 for lists made afresh at every look
    turn: float
    cos_turn: float


def near_lists(
    n_sensors: int, n_objects: int, n_segments: int, keep: float, turn: float
) -> NearLists:
    """Empty near lists for a robot, to be marked out of date (`forget` ALL) before use.

    The robot has n_sensors, in worlds of up to n_objects discs or targets and n_segments segments;
    keep, turn: KEEP and TURN to keep them over steps, or 0.0 for lists made afresh at every look.
    (Made in Python and handed to the loops that use them, which do not allocate.)
    """
    return NearLists(
        np.empty((n_sensors, n_objects, 3)), np.empty(n_sensors, dtype=np.int64),
        np.empty((n_sensors, 4)), np.empty(n_segments, dtype=np.uint64), float(keep),
        float(turn), math.cos(turn),
    )  # fmt: skip


@helper
def forget(made: np.ndarray, sens: np.ndarray, kind: float) -> None:
    """Mark the kept lists of the sensors of one kind (any kind: ALL) as out of date.

    Their objects moved or one went, or the robot is new: they are made again at the next look.
    made: NearLists.made.
    """
    for k in range(sens.shape[0]):
        if kind == ALL or sens[k, S_KIND] == kind:
            made[k, 0] = math.nan


@helper
def out_of_date(
    made: np.ndarray, keep: float, turn: float, cos_turn: float, cut: float, px: float,
    py: float, c: float, s: float,
) -> float:  # fmt: skip
    """Whether a group's lists must be made again, now that its apex is at p.

    The group is its row of NearLists.made, the lists' keep, turn and cos_turn, and its cutoff cut;
    c and s are the heading's cosine and sine. If the lists must be made again, records these in
    made and returns how far beyond an edge line of its wedge (less its radius) a disc may lie when
    the list is made and still be seen while it serves; else returns NaN.
    """
    half = 0.5 * keep
    ox, oy = px - made[0], py - made[1]
    moved = not ox * ox + oy * oy <= half * half  # or never made (NaN)
    if not (moved or c * made[2] + s * made[3] < cos_turn):
        return math.nan
    made[0], made[1], made[2], made[3] = px, py, c, s
    turning = turn * (cut + half) if turn > 0.0 else 0.0  # (no 0 * inf)
    return WEDGE_SLACK + half + turning


@helper
def near_discs(
    g: Wedge, cut: float, xs: np.ndarray, ys: np.ndarray, rs: np.ndarray, present: np.ndarray,
    n: int, out: np.ndarray,
) -> int:  # fmt: skip
    """The first n discs present that may come within cut of the wedge g, into out; how many.

    present: their flags, or an empty array for all. A disc counts when it may come within cut of
    the wedge's apex and does not lie wholly more than its slack beyond one of its edge lines; rows
    x, y, r, in order.
    """
    m = 0
    side = g.slack
    for j in range(n):
        if present.shape[0] > 0 and not present[j]:
            continue
        ox, oy, r = xs[j] - g.px, ys[j] - g.py, rs[j]
        lim, reach = cut + r, side + r
        if ox * ox + oy * oy > lim * lim:
            continue
        if g.rx * oy - g.ry * ox < -reach or g.lx * oy - g.ly * ox > reach:
            continue
        out[m, 0], out[m, 1], out[m, 2] = xs[j], ys[j], r
        m += 1
    return m


@helper
def near_segments(g: Wedge, cut: float, seg: np.ndarray, n: int, out: np.ndarray) -> int:
    """Indices (into out) of the first n segments near the group's wedge.

    Those whose bounding boxes come within cut of the group's apex, and which do not lie wholly
    beyond one edge line of its wedge.
    """
    m = 0
    px, py, slack = g.px, g.py, g.slack
    for i in range(n):
        ax, ay, bx, by = seg[i, 0], seg[i, 1], seg[i, 2], seg[i, 3]
        if max(ax, bx) < px - cut or min(ax, bx) > px + cut:
            continue
        if max(ay, by) < py - cut or min(ay, by) > py + cut:
            continue
        qx, qy, ex, ey = ax - px, ay - py, bx - px, by - py
        if max(g.rx * qy - g.ry * qx, g.rx * ey - g.ry * ex) < -slack:
            continue
        if min(g.lx * qy - g.ly * qx, g.lx * ey - g.ly * ex) > slack:
            continue
        out[m] = i
        m += 1
    return m
