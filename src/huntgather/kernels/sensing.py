"""Sector proximity sensors (SPEC "Sensors"), compiled: distance to the closest object inside.

A sensor's sector is the wedge between two edge rays from its mount point; what one wedge sees
of one object is in `sectors`. The rays are the robot-frame edge vectors turned by the heading,
so a sensor costs no trigonometry per object or per sensor.

An obstacle sensor whose mount lies inside an obstacle, or beyond a boundary wall, sees
distance 0 (reads 1); target sensors see only present targets and are not occluded.

Every search takes a cutoff: objects that cannot come closer than it are skipped. Readings use
the sensor's range (anything further reads 0 anyway); raw distances use infinity. Sensors that
share a mount point, kind and range (the usual left and right pair) share one list of the
objects close enough to matter, made in a first pass over the world's objects (segments
wholly beyond an edge line of the group's wedge are left out too). The disc pass is branch-free;
the segment pass branches, since which walls are near changes only now and then for a robot.

A robot moves a few millimetres a step, so the lists of discs and targets are kept from step to
step (`NearLists`): made with the cutoff widened by KEEP, a list holds every object within the
cutoff for as long as the apex stays within KEEP / 2 of where it was made, and the sector tests
still apply the exact cutoff, so the readings are those of a fresh list, bit for bit. A list is
made again when the apex has moved further, or when its objects have moved or gone (`forget`).
A walled arena's boundary walls are not segments here but its box (`sectors.box_distance`):
four line tests instead of four segment clips.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from huntgather.kernels.constants import (
    OBSTACLE,
    PRESENCE,
    S_GLX,
    S_GLY,
    S_GRX,
    S_GRY,
    S_KIND,
    S_LX,
    S_LY,
    S_MX,
    S_MY,
    S_OUTPUT,
    S_RANGE,
    S_RX,
    S_RY,
    S_SLACK,
    W_DISCS,
    W_POLYS,
    W_SEGS,
    W_TARGETS,
    W_WALLS,
)
from huntgather.kernels.jit import helper, inlined, kernel
from huntgather.kernels.layout import WorldArrays, WorldRow
from huntgather.kernels.sectors import box_distance, inside_polygon, sector_disc, sector_segment

INF = math.inf
#: How much wider than the cutoff a kept list of nearby objects is made (m); the list serves
#: while its group's apex stays within half of this of where it was made.
KEEP = 0.1


@inlined
def buried(px: float, py: float, row: WorldRow) -> bool:
    """Whether a point lies inside a polygon or, in a walled arena, beyond the walls."""
    if row.wi[W_WALLS] and (px < 0.0 or py < 0.0 or px > row.width or py > row.height):
        return True
    for p in range(row.wi[W_POLYS]):  # noqa: SIM110 (a plain loop compiles to the simplest code)
        if inside_polygon(row.poly, row.poly_c, p, px, py):
            return True
    return False


class Wedge(NamedTuple):
    """A sensor group's wedge in the world frame: apex p, right and left edge vectors, slack."""

    px: float
    py: float
    rx: float
    ry: float
    lx: float
    ly: float
    slack: float


class NearLists(NamedTuple):
    """Each sensor group's list of the discs (or targets) close enough to matter, kept over
    steps: rows by the group's leading sensor."""

    index: np.ndarray  # (S, max(N, T)) uint64: the objects
    count: np.ndarray  # (S,) int64: how many
    apex: np.ndarray  # (S, 2): where the group's apex was when the list was made (NaN: never)
    segments: np.ndarray  # (G,) uint64: scratch for the segments near the apex (made each step)
    keep: float  # KEEP, or 0.0 for lists made afresh at every look


@kernel
def near_lists(n_sensors: int, n_objects: int, n_segments: int, keep: float) -> NearLists:
    """Out-of-date lists for a robot with n_sensors in worlds of up to n_objects discs or
    targets and n_segments segments; keep: KEEP to keep them over steps, or 0.0."""
    return NearLists(
        np.empty((n_sensors, n_objects), dtype=np.uint64), np.zeros(n_sensors, dtype=np.int64),
        np.full((n_sensors, 2), np.nan), np.empty(n_segments, dtype=np.uint64), keep,
    )  # fmt: skip


@helper
def forget(lists: NearLists, sens: np.ndarray, kind: float) -> None:
    """Mark the kept lists of the sensors of one kind as out of date (their objects moved or
    one went): they are made again at the next look."""
    for k in range(sens.shape[0]):
        if sens[k, S_KIND] == kind:
            lists.apex[k, 0] = math.nan


@helper
def near_discs(
    g: Wedge, cut: float, xs: np.ndarray, ys: np.ndarray, rs: np.ndarray, n: int, out: np.ndarray
) -> int:
    """Indices (into out) of the first n discs that may come within cut of the group's apex;
    how many. (A test against the group's wedge here costs more than it saves.)"""
    m = 0
    for j in range(n):
        ox, oy, lim = xs[j] - g.px, ys[j] - g.py, cut + rs[j]
        out[m] = j
        m += ox * ox + oy * oy <= lim * lim
    return m


@inlined
def near_targets(g: Wedge, cut: float, row: WorldRow, out: np.ndarray) -> int:
    """Indices (into out) of the present targets that may come within cut of the group's apex;
    how many."""
    m = 0
    for j in range(row.wi[W_TARGETS]):
        ox, oy, lim = row.txs[j] - g.px, row.tys[j] - g.py, cut + row.tr[j]
        out[m] = j
        m += (ox * ox + oy * oy <= lim * lim) & row.present[j]
    return m


@helper
def near_segments(g: Wedge, cut: float, seg: np.ndarray, n: int, out: np.ndarray) -> int:
    """Indices (into out) of the first n segments whose bounding boxes come within cut of the
    group's apex, and which do not lie wholly beyond one edge line of its wedge."""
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


@helper
def group_leads(sens: np.ndarray, cuts: np.ndarray, out: np.ndarray) -> None:
    """Which sensors lead a group, into out (S,): those that share no mount, kind and cutoff
    with the sensor before them. The others reuse the leader's apex and its near lists."""
    for k in range(sens.shape[0]):
        out[k] = k == 0 or not (
            sens[k, S_MX] == sens[k - 1, S_MX]
            and sens[k, S_MY] == sens[k - 1, S_MY]
            and sens[k, S_KIND] == sens[k - 1, S_KIND]
            and cuts[k] == cuts[k - 1]
        )


@inlined
def sense_robot(
    x: float, y: float, c: float, s: float, sens: np.ndarray, row: WorldRow, cuts: np.ndarray,
    leads: np.ndarray, out: np.ndarray, lists: NearLists,
) -> None:  # fmt: skip
    """What every sensor of one robot at (x, y), heading cosine c and sine s, sees: out (S,).

    sens: the sensor table (S, N_SENSOR_COLUMNS). out gets the distance to the closest object
    inside each sector, or inf when none is within the sensor's cutoff (cuts, (S,): the ranges,
    for readings, or inf). leads (S,): `group_leads` of sens and cuts. lists: the groups' lists
    of objects close enough, made again here when out of date.
    """
    px = py = 0.0
    lead = n_d = n_s = 0
    inside = False
    near_d, near_s, half = lists.index, lists.segments, 0.5 * lists.keep
    for k in range(sens.shape[0]):
        kind, cut = sens[k, S_KIND], cuts[k]
        if leads[k]:
            lead = k
            m0, m1 = sens[k, S_MX], sens[k, S_MY]
            px = x + c * m0 - s * m1
            py = y + s * m0 + c * m1
            g = Wedge(
                px, py, c * sens[k, S_GRX] - s * sens[k, S_GRY],
                s * sens[k, S_GRX] + c * sens[k, S_GRY], c * sens[k, S_GLX] - s * sens[k, S_GLY],
                s * sens[k, S_GLX] + c * sens[k, S_GLY], sens[k, S_SLACK],
            )  # fmt: skip
            ox, oy = px - lists.apex[k, 0], py - lists.apex[k, 1]
            if not ox * ox + oy * oy <= half * half:  # moved too far, or out of date (NaN)
                lists.apex[k, 0], lists.apex[k, 1] = px, py
                wide = cut + lists.keep
                if kind == OBSTACLE:
                    nd = near_discs(g, wide, row.dxs, row.dys, row.dr, row.wi[W_DISCS], near_d[k])
                else:
                    nd = near_targets(g, wide, row, near_d[k])
                lists.count[k] = nd
            n_d = lists.count[k]
            if kind == OBSTACLE:
                inside = buried(px, py, row)
                n_s = 0
                if row.wi[W_SEGS] > 0:
                    n_s = near_segments(g, cut, row.seg, row.wi[W_SEGS], near_s)
        urx = c * sens[k, S_RX] - s * sens[k, S_RY]
        ury = s * sens[k, S_RX] + c * sens[k, S_RY]
        ulx = c * sens[k, S_LX] - s * sens[k, S_LY]
        uly = s * sens[k, S_LX] + c * sens[k, S_LY]
        best = INF
        if kind == OBSTACLE:
            if inside:
                best = 0.0
            else:
                if row.wi[W_WALLS]:
                    best = box_distance(px, py, urx, ury, ulx, uly, row.width, row.height, cut)
                for q in range(n_d):
                    j = near_d[lead, q]
                    d = sector_disc(
                        px, py, urx, ury, ulx, uly, row.dxs[j], row.dys[j], row.dr[j],
                        min(cut, best),
                    )  # fmt: skip
                    best = min(best, d)
                for q in range(n_s):
                    g = near_s[q]
                    d = sector_segment(
                        px, py, urx, ury, ulx, uly, row.seg[g, 0], row.seg[g, 1], row.seg[g, 2],
                        row.seg[g, 3], min(cut, best),
                    )  # fmt: skip
                    best = min(best, d)
        else:
            for q in range(n_d):
                j = near_d[lead, q]
                d = sector_disc(
                    px, py, urx, ury, ulx, uly, row.txs[j], row.tys[j], row.tr[j], min(cut, best)
                )
                best = min(best, d)
        out[k] = best


@helper
def reading(d: float, rng: float, output: int) -> float:
    """A distance as a reading: proximity 1 - d/range, or presence 1; 0 beyond the range."""
    if d <= rng:
        return 1.0 if output == PRESENCE else 1.0 - d / rng
    return 0.0


@helper
def world_row(
    w: WorldArrays, b: int, dxs: np.ndarray, dys: np.ndarray, dr: np.ndarray, txs: np.ndarray,
    tys: np.ndarray, tr: np.ndarray, present: np.ndarray,
) -> WorldRow:  # fmt: skip
    """World b's rows of the batch arrays, with the given disc and target arrays (N,), (T,).

    The rows are views made without reference counting: use this only from helpers (code
    compiled without it), never from a kernel.
    """
    return WorldRow(
        dxs, dys, dr, txs, tys, tr, present, w.seg[b], w.poly[b], w.poly_c[b], w.wi[b],
        w.wf[b, 0], w.wf[b, 1],
    )  # fmt: skip


@kernel
def sense_batch(
    w: WorldArrays, disc_r: np.ndarray, target_r: np.ndarray, sens: np.ndarray, frame: np.ndarray,
    dx: np.ndarray, dy: np.ndarray, tx: np.ndarray, ty: np.ndarray, present: np.ndarray,
    cuts: np.ndarray,
) -> np.ndarray:  # fmt: skip
    """`sense_robot` for every robot; frame (B, 4): x, y and the heading's cosine and sine."""
    out = np.empty((frame.shape[0], sens.shape[0]))
    leads = np.empty(sens.shape[0], dtype=np.bool_)
    group_leads(sens, cuts, leads)
    lists = near_lists(sens.shape[0], max(dx.shape[1], tx.shape[1]), w.seg.shape[1], 0.0)
    sense_rows(w, disc_r, target_r, sens, frame, dx, dy, tx, ty, present, cuts, leads, out, lists)
    return out


@helper
def sense_rows(
    w: WorldArrays, disc_r: np.ndarray, target_r: np.ndarray, sens: np.ndarray, frame: np.ndarray,
    dx: np.ndarray, dy: np.ndarray, tx: np.ndarray, ty: np.ndarray, present: np.ndarray,
    cuts: np.ndarray, leads: np.ndarray, out: np.ndarray, lists: NearLists,
) -> None:  # fmt: skip
    """The loop of `sense_batch`, with its working arrays (lists made afresh for each robot)."""
    for b in range(frame.shape[0]):
        row = world_row(w, b, dx[b], dy[b], disc_r[b], tx[b], ty[b], target_r[b], present[b])
        x, y, c, s = frame[b, 0], frame[b, 1], frame[b, 2], frame[b, 3]
        lists.apex[:, 0] = math.nan
        sense_robot(x, y, c, s, sens, row, cuts, leads, out[b], lists)


@kernel
def readings_of(dist: np.ndarray, sens: np.ndarray) -> np.ndarray:
    """`reading` for distances (B, S) of the sensors in a sensor table."""
    out = np.empty(dist.shape)
    for b in range(dist.shape[0]):
        for k in range(dist.shape[1]):
            out[b, k] = reading(dist[b, k], sens[k, S_RANGE], int(sens[k, S_OUTPUT]))
    return out
