"""The kernels' data layout: a few plain arrays per batch, and how to build them.

Compiled code is fastest, and compiles fastest, when it handles few arrays: every array a
function receives is a handful of machine words, and every view or copy of one touches a
reference count. So the per-world facts, the per-robot state, the sensors and the body are
packed into small tables with named columns (huntgather.kernels.constants), and the named
tuples below only carry them between Python and the top-level kernels, which unpack them once.
Axis 0 of every per-world array is the world (the robot) in the batch. The kernels know only
these arrays; `huntgather.sim.packing` builds them from worlds, robots and scenes.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from huntgather.kernels import constants as k

F64 = NDArray[np.float64]
I64 = NDArray[np.int64]
Bool = NDArray[np.bool_]
#: A robot's body table (`Robot.body_table`): the array, or in the fused loop a tuple of its
#: numbers, which stay in registers. The helpers that take one are compiled for each.
BodyTable = np.ndarray | tuple[float, ...]


class WorldArrays(NamedTuple):
    """What does not move, for B worlds."""

    wf: F64  # (B, 2): arena width, height
    wi: I64  # (B, N_WORLD_INTS): counts and rules, columns W_*
    seg: F64  # (B, G, 4): ax, ay, bx, by; segment obstacles and polygon edges (a walled
    # arena's walls are its box, wf)
    poly: F64  # (B, P, V, 4): vertex x, y and the edge to the next vertex, counter-clockwise
    poly_c: F64  # (B, P, 4): a circle around each polygon (x, y, radius), vertex count


class DiscSet(NamedTuple):
    """Discs (obstacles or targets) of B worlds, padded to N; see sim.moving.DiscArrays."""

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
    """One robot's world, as the hot loops see it.

    Its rows of the batch arrays, and where its discs and targets are now.
    """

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
