"""One 10 ms step of one robot: drive, then collisions, gathering and coverage at the new pose.

These are the engine's rules, written once: the stepwise Simulator calls the batch kernels
below, and the fused rollout calls the per-robot functions inside its episode loop. A step
reports what happened in `ev` (4,), slots in event order (constants.EV_*): collision started,
episode ended by the collision, index of the target gathered (or -1), episode ended with every
target gathered.
"""

from __future__ import annotations

import math

import numpy as np

from huntgather.kernels.bodies import body_overlaps, cover, nearest_gap, rest_step
from huntgather.kernels.constants import (
    ANCHOR_X,
    ANCHOR_Y,
    B_OFFSET,
    B_RADIUS,
    B_REACH,
    B_STENCIL,
    COLLISIONS,
    CONTACT,
    COS,
    DIST,
    DONE,
    END_STEP,
    EPS,
    FIRST_GATHER,
    GATHER_DISTANCE,
    GATHERED,
    IN_CONTACT,
    REST,
    REST_SPEED,
    REST_TIME,
    SIN,
    STALL,
    W_CELLS_X,
    W_CELLS_Y,
    W_END_ON_COLLISION,
    W_REPLACE,
    W_TARGETS,
    W_TOUCH,
    WL,
    WR,
    X,
    Y,
)
from huntgather.kernels.jit import helper, inlined, kernel, loop
from huntgather.kernels.kinematics import drive
from huntgather.kernels.layout import BodyTable, DiscSet, State, WorldArrays, WorldRow
from huntgather.kernels.motion import locate
from huntgather.kernels.sensing import world_row


@inlined
def move(
    sf: np.ndarray, si: np.ndarray, m0: float, m1: float, bp: BodyTable, dt: float
) -> tuple[float, float, float, float]:
    """Drive one robot (state rows sf, si) for a step; a finished robot stands still.

    Returns where it is: x, y and the heading's cosine and sine (also in sf), which the step
    goes on with without reading them back.
    """
    if si[DONE]:
        sf[WL], sf[WR] = 0.0, 0.0
        return sf[X], sf[Y], sf[COS], sf[SIN]
    x, y, _, c, s = drive(sf, m0, m1, bp, dt)
    sf[DIST] += abs(0.5 * (sf[WL] + sf[WR])) * dt
    return x, y, c, s


@helper
def finish(si: np.ndarray, step: int) -> bool:
    """End a robot's episode at this step; False if it had already ended."""
    if si[DONE]:
        return False
    si[DONE], si[END_STEP] = 1, step
    return True


@inlined
def cover_body(
    sf: np.ndarray, si: np.ndarray, visited: np.ndarray, wi: np.ndarray, bp: BodyTable
) -> None:
    """Mark the coverage cells under one robot's body (state rows sf, si, visited)."""
    cx, cy = sf[X] + bp[B_OFFSET] * sf[COS], sf[Y] + bp[B_OFFSET] * sf[SIN]
    cells_x, cells_y, stencil = wi[W_CELLS_X], wi[W_CELLS_Y], int(bp[B_STENCIL])
    cover(sf, si, visited, cells_x, cells_y, cx, cy, bp[B_RADIUS], stencil)


@helper
def cover_start(
    sf: np.ndarray, si: np.ndarray, visited: np.ndarray, wi: np.ndarray, bp: BodyTable
) -> None:
    """`cover_body` at the start of an episode (a call: the rollout's loop inlines it once)."""
    cover_body(sf, si, visited, wi, bp)


@inlined
def settle(
    sf: np.ndarray, si: np.ndarray, visited: np.ndarray, row: WorldRow, bp: BodyTable,
    live: bool, step: int, dt: float, c: float, s: float, ev: np.ndarray, keep: bool,
) -> None:  # fmt: skip
    """Collisions, the rest clock, gathering and coverage after one robot's move to `step`.

    sf, si, visited: the robot's state rows; row: its world, with discs and targets where they
    are at the step's end. live says whether the robot was running when the step began (one
    whose episode a collision ends may still gather in the same step); c, s: cosine and sine
    of its heading. keep: whether the discs stood still since the last step, so that the
    clearance found then still holds (`bodies.body_overlaps`).
    """
    ev[0], ev[1], ev[2], ev[3] = 0, 0, -1, 0
    wi, rb, n_t = row.wi, bp[B_RADIUS], row.wi[W_TARGETS]
    x, y = sf[X], sf[Y]
    cx, cy = x + bp[B_OFFSET] * c, y + bp[B_OFFSET] * s
    overlap = live and body_overlaps(sf, cx, cy, rb, row, keep)
    if overlap:
        sf[CONTACT] += dt
    if overlap and not si[IN_CONTACT]:
        si[COLLISIONS] += 1
        ev[0] = 1
        if wi[W_END_ON_COLLISION] and finish(si, step):
            ev[1] = 1
    si[IN_CONTACT] = overlap

    slow = max(abs(sf[WL]), abs(sf[WR])) < REST_SPEED
    fx, fy = x + bp[B_REACH] * c, y + bp[B_REACH] * s
    sf[ANCHOR_X], sf[ANCHOR_Y], rest = rest_step(
        slow, fx, fy, sf[ANCHOR_X], sf[ANCHOR_Y], sf[REST], dt
    )
    rest = rest if live else 0.0
    resting = rest >= REST_TIME - EPS
    near, nearest = False, 0
    if resting:  # how close the nearest target is matters only to a robot at rest
        gap, nearest = nearest_gap(fx, fy, 0.0, row.txs, row.tys, row.tr, row.present, n_t)
        near = gap <= GATHER_DISTANCE
    if resting and live and not near:
        sf[STALL] = max(sf[STALL], rest)
    sf[REST] = rest
    gather = -1
    if live and wi[W_TOUCH]:
        touch, hit = nearest_gap(cx, cy, rb, row.txs, row.tys, row.tr, row.present, n_t)
        if touch <= 0.0:
            gather = hit
    elif live and resting and near:
        gather = nearest
    if gather >= 0:
        si[GATHERED] += 1
        if math.isnan(sf[FIRST_GATHER]):
            sf[FIRST_GATHER] = step * dt
        sf[REST] = 0.0
        ev[2] = gather
        if not wi[W_REPLACE]:
            row.present[gather] = False
            left = False  # (a loop: np.any would be one more function to compile)
            for j in range(n_t):
                left |= row.present[j]
            if not left and finish(si, step):
                ev[3] = 1
    if not si[DONE]:
        cover_body(sf, si, visited, wi, bp)


@kernel
def move_batch(st: State, motors: np.ndarray, bp: np.ndarray, dt: float) -> np.ndarray:
    """`move` for every robot with motor commands (B, 2); returns who was live, (B,)."""
    sf, si = st.sf, st.si
    live = np.empty(sf.shape[0], dtype=np.bool_)
    for b in range(sf.shape[0]):
        live[b] = si[b, DONE] == 0
        move(sf[b], si[b], motors[b, 0], motors[b, 1], bp, dt)
    return live


def settle_batch(
    w: WorldArrays, discs: DiscSet, targets: DiscSet, bp: np.ndarray, st: State,
    live: np.ndarray, step: int, dt: float,
) -> np.ndarray:  # fmt: skip
    """`settle` for every robot at the end of a step; returns the step's events, (B, 4)."""
    ev = np.empty((st.sf.shape[0], 4), dtype=np.int64)
    dxs, dys = np.empty(discs.x0.shape[1]), np.empty(discs.x0.shape[1])
    txs, tys = np.empty(targets.x0.shape[1]), np.empty(targets.x0.shape[1])
    settle_rows(w, discs, targets, bp, st, live, step, dt, ev, dxs, dys, txs, tys)
    return ev


@loop
def settle_rows(
    w: WorldArrays, discs: DiscSet, targets: DiscSet, bp: np.ndarray, st: State,
    live: np.ndarray, step: int, dt: float, ev: np.ndarray, dxs: np.ndarray, dys: np.ndarray,
    txs: np.ndarray, tys: np.ndarray,
) -> None:  # fmt: skip
    """The loop of `settle_batch`, with its working arrays."""
    sf, si, t = st.sf, st.si, step * dt
    for b in range(sf.shape[0]):
        width, height = w.wf[b, 0], w.wf[b, 1]
        locate(discs, b, t, width, height, dxs, dys)
        locate(targets, b, t, width, height, txs, tys)
        row = world_row(w, b, dxs, dys, discs.r[b], txs, tys, targets.r[b], st.present[b])
        c, s = sf[b, COS], sf[b, SIN]
        settle(sf[b], si[b], st.visited[b], row, bp, live[b], step, dt, c, s, ev[b], False)


@kernel
def cover_batch(w: WorldArrays, bp: np.ndarray, st: State) -> None:
    """Mark the cells under every running robot's body (at the start of an episode)."""
    for b in range(st.sf.shape[0]):
        if not st.si[b, DONE]:
            cover_body(st.sf[b], st.si[b], st.visited[b], w.wi[b], bp)
