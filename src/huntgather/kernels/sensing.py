"""Sector proximity sensors (SPEC "Sensors"), compiled: distance to the closest object inside.

A sensor's sector is the wedge between two edge rays from its mount point; what one wedge sees
of one object is in `sectors`. The rays are the robot-frame edge vectors turned by the heading,
so a sensor costs no trigonometry per object or per sensor.

An obstacle sensor whose mount lies inside an obstacle, or beyond a boundary wall, sees
distance 0 (reads 1); target sensors see only present targets and are not occluded.

Every search takes a cutoff: objects that cannot come closer than it are skipped. Readings use
the sensor's range (anything further reads 0 anyway); raw distances use infinity. Sensors that
share a mount point, kind and range (the usual left and right pair) form a group: they share
the apex and the list of segments near it (those not wholly beyond an edge line of the group's
wedge), made at every look.

Each sensor's list of the discs (or targets) it may see is kept from step to step
(`nearby.NearLists`).

A walled arena's boundary walls are not segments here but its box (`sectors.box_distance`):
four line tests instead of four segment clips.
"""

from __future__ import annotations

import math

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
from huntgather.kernels.jit import helper, inlined, kernel, loop
from huntgather.kernels.layout import WorldArrays, WorldRow
from huntgather.kernels.nearby import (
    ALL,
    NearLists,
    Wedge,
    forget,
    near_discs,
    near_lists,
    near_segments,
    out_of_date,
)
from huntgather.kernels.sectors import box_distance, inside_polygon, sector_disc, sector_segment

INF = math.inf


@inlined
def buried(px: float, py: float, row: WorldRow) -> bool:
    """Whether a point lies inside a polygon or, in a walled arena, beyond the walls."""
    if row.wi[W_WALLS] and (px < 0.0 or py < 0.0 or px > row.width or py > row.height):
        return True
    for p in range(row.wi[W_POLYS]):  # noqa: SIM110 (a plain loop compiles to the simplest code)
        if inside_polygon(row.poly, row.poly_c, p, px, py):
            return True
    return False


def group_leads(sens: np.ndarray, cuts: np.ndarray) -> np.ndarray:
    """Which sensors lead a group, (S,).

    Those that share no mount, kind and cutoff with the sensor before them. The others reuse the
    leader's apex and its list of segments. (Plain numpy, worked out once before a loop.)
    """
    leads = np.ones(sens.shape[0], dtype=np.bool_)
    leads[1:] = ~(
        (sens[1:, S_MX] == sens[:-1, S_MX])
        & (sens[1:, S_MY] == sens[:-1, S_MY])
        & (sens[1:, S_KIND] == sens[:-1, S_KIND])
        & (cuts[1:] == cuts[:-1])
    )
    return leads


def reading_terms(sens: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """What `reading` takes of each sensor in a sensor table, (S,) each.

    Its range (the cutoff), 1 / range and whether it reads presence. (Plain numpy, once before a
    loop.)
    """
    ranges = np.ascontiguousarray(sens[:, S_RANGE])
    return ranges, 1.0 / ranges, np.ascontiguousarray(sens[:, S_OUTPUT] == PRESENCE)


@helper
def reading(d: float, rng: float, inverse: float, presence: bool) -> float:
    """A distance as a reading: proximity 1 - d/range, or (presence) 1; 0 beyond the range.

    inverse is 1/range, made once per sensor: the distance is multiplied by it rather than
    divided by the range, which is quicker, and the reading stays within [0, 1] (rounded,
    range * (1/range) never exceeds 1).
    """
    if d <= rng:
        return 1.0 if presence else 1.0 - d * inverse
    return 0.0


@inlined
def sense_robot(
    x: float, y: float, c: float, s: float, sens: np.ndarray, row: WorldRow, cuts: np.ndarray,
    leads: np.ndarray, out: np.ndarray, lists: NearLists, inverse: np.ndarray,
    presence: np.ndarray, as_readings: bool,
) -> None:  # fmt: skip
    """What every sensor of one robot at (x, y), heading cosine c and sine s, sees: out (S,).

    sens: the sensor table (S, N_SENSOR_COLUMNS). out gets the distance to the closest object
    inside each sector, or inf when none is within the sensor's cutoff (cuts, (S,): the ranges,
    for readings, or inf); or (as_readings, with the ranges as cutoffs) its `reading`, with
    inverse and presence (S,) as that takes them. leads (S,): `group_leads` of sens and cuts.
    lists: each sensor's list of the discs or targets it may see (`nearby`), made again here
    when out of date.
    """
    px = py = side = 0.0
    n_s = 0
    inside = renew = False
    near_d, near_s = lists.discs, lists.segments
    for k in range(sens.shape[0]):
        kind, cut = sens[k, S_KIND], cuts[k]
        if leads[k]:
            m0, m1 = sens[k, S_MX], sens[k, S_MY]
            px = x + c * m0 - s * m1
            py = y + s * m0 + c * m1
            side = out_of_date(
                lists.made[k], lists.keep, lists.turn, lists.cos_turn, cut, px, py, c, s
            )  # fmt: skip
            renew = not math.isnan(side)
            if kind == OBSTACLE:
                inside = buried(px, py, row)
                n_s = 0
                if row.wi[W_SEGS] > 0:
                    g = Wedge(
                        px, py, c * sens[k, S_GRX] - s * sens[k, S_GRY],
                        s * sens[k, S_GRX] + c * sens[k, S_GRY],
                        c * sens[k, S_GLX] - s * sens[k, S_GLY],
                        s * sens[k, S_GLX] + c * sens[k, S_GLY], sens[k, S_SLACK],
                    )  # fmt: skip
                    n_s = near_segments(g, cut, row.seg, row.wi[W_SEGS], near_s)
        urx = c * sens[k, S_RX] - s * sens[k, S_RY]
        ury = s * sens[k, S_RX] + c * sens[k, S_RY]
        ulx = c * sens[k, S_LX] - s * sens[k, S_LY]
        uly = s * sens[k, S_LX] + c * sens[k, S_LY]
        if renew:  # the group's lists are out of date: this sensor's too
            own = Wedge(px, py, urx, ury, ulx, uly, side)
            wide = cut + lists.keep
            if kind == OBSTACLE:
                lists.count[k] = near_discs(
                    own, wide, row.dxs, row.dys, row.dr, row.present[:0], row.wi[W_DISCS],
                    near_d[k],
                )  # fmt: skip
            else:
                lists.count[k] = near_discs(
                    own, wide, row.txs, row.tys, row.tr, row.present, row.wi[W_TARGETS], near_d[k]
                )  # fmt: skip
        n_d = lists.count[k]
        best = INF
        if kind == OBSTACLE:
            if inside:
                best = 0.0
            else:
                if row.wi[W_WALLS]:
                    best = box_distance(px, py, urx, ury, ulx, uly, row.width, row.height, cut)
                for q in range(n_d):
                    d = sector_disc(
                        px, py, urx, ury, ulx, uly, near_d[k, q, 0], near_d[k, q, 1],
                        near_d[k, q, 2], min(cut, best),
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
                d = sector_disc(
                    px, py, urx, ury, ulx, uly, near_d[k, q, 0], near_d[k, q, 1], near_d[k, q, 2],
                    min(cut, best),
                )  # fmt: skip
                best = min(best, d)
        out[k] = reading(best, cut, inverse[k], presence[k]) if as_readings else best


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


def sensor_terms(
    sens: np.ndarray, as_readings: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """What `sense_rows` takes of a sensor table besides the table: cuts, leads, inverse, presence.

    Each is (S,): the cutoffs (the ranges for readings, else inf), `group_leads` of them, and
    `reading_terms`' 1 / range and presence. They depend on the table alone, so a caller that
    senses step after step can make them once and pass them to `sense_batch`. (Plain numpy.)
    """
    ranges, inverse, presence = reading_terms(sens)
    cuts = ranges if as_readings else np.full(sens.shape[0], np.inf)
    return cuts, group_leads(sens, cuts), inverse, presence


def sense_batch(
    w: WorldArrays, disc_r: np.ndarray, target_r: np.ndarray, sens: np.ndarray, frame: np.ndarray,
    dx: np.ndarray, dy: np.ndarray, tx: np.ndarray, ty: np.ndarray, present: np.ndarray,
    as_readings: bool,
    terms: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:  # fmt: skip
    """`sense_robot` for every robot, (B, S).

    frame (B, 4): x, y and the heading's cosine and sine. as_readings: readings (searches cut off
    at the sensors' ranges); else distances at any range (inf where nothing is in sight).
    terms: `sensor_terms(sens, as_readings)`, made here when not given.
    """
    out = np.empty((frame.shape[0], sens.shape[0]))
    cuts, leads, inverse, presence = terms or sensor_terms(sens, as_readings)
    lists = near_lists(sens.shape[0], max(dx.shape[1], tx.shape[1]), w.seg.shape[1], 0.0, 0.0)
    sense_rows(
        w, disc_r, target_r, sens, frame, dx, dy, tx, ty, present, cuts, leads, out, lists,
        inverse, presence, bool(as_readings),
    )  # fmt: skip
    return out


@loop
def sense_rows(
    w: WorldArrays, disc_r: np.ndarray, target_r: np.ndarray, sens: np.ndarray, frame: np.ndarray,
    dx: np.ndarray, dy: np.ndarray, tx: np.ndarray, ty: np.ndarray, present: np.ndarray,
    cuts: np.ndarray, leads: np.ndarray, out: np.ndarray, lists: NearLists, inverse: np.ndarray,
    presence: np.ndarray, as_readings: bool,
) -> None:  # fmt: skip
    """The loop of `sense_batch`, with its working arrays (lists made afresh for each robot)."""
    for b in range(frame.shape[0]):
        row = world_row(w, b, dx[b], dy[b], disc_r[b], tx[b], ty[b], target_r[b], present[b])
        x, y, c, s = frame[b, 0], frame[b, 1], frame[b, 2], frame[b, 3]
        forget(lists.made, sens, ALL)
        sense_robot(
            x, y, c, s, sens, row, cuts, leads, out[b], lists, inverse, presence, as_readings
        )  # fmt: skip


@kernel
def readings_of(dist: np.ndarray, sens: np.ndarray) -> np.ndarray:
    """`reading` for distances (B, S) of the sensors in a sensor table."""
    out = np.empty(dist.shape)
    for b in range(dist.shape[0]):
        for k in range(dist.shape[1]):
            rng = sens[k, S_RANGE]
            out[b, k] = reading(dist[b, k], rng, 1.0 / rng, sens[k, S_OUTPUT] == PRESENCE)
    return out
