"""The robot's-eye view: what the teaching window shows of the world in its robot view.

The window fogs the map and draws only what the robot can sense: the parts of obstacles and
walls inside the two obstacle sectors, and the balls touching the two target sectors, within
the sensors' range (apex at the front mount, 0.18 m ahead of the axle; beams 60 degrees wide at
+-15 degrees; range 1 m: the paper's robot). `RobotsEyeView.look` computes exactly that from the
world: obstacle boundaries sampled every 2 cm (discs, polygon edges, segments, arena walls), a
sample drawn if it lies inside an obstacle sector; a ball drawn whole if any part of it lies
inside a target sector, labelled with the sectors it touches; `RobotsEyeView.see` gives the same
as arrays. Only the samples bucketed near the robot (cells of CELL, each keeping the samples
within SEEN of it) are tested, which draws what testing them all would: a drawn sample is within
MOUNT + RANGE of the axle. The scripted people (`people`) decide from this view alone. Positions
are in the robot frame: x forward from the axle, y left.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

__all__ = ["CANDIDATES", "REACH", "RobotsEyeView", "Sight", "free_candidates", "free_dirs", "wrap"]

F64 = NDArray[np.float64]
BODY, MARGIN, RAY_LEN = 0.10, 0.03, 1.0
OFFSET, REACH = 0.08, 0.18  # body centre ahead of the axle; front = axle + 0.18
MOUNT = 0.18  # sensor apex ahead of the axle
SENSOR_DIR, HALF_BEAM, RANGE = math.radians(15.0), math.radians(30.0), 1.0
SAMPLE = 0.02
CANDIDATES = np.radians(np.arange(-90, 91, 15))
#: The candidates' unit vectors, as columns (13, 1) against a row of obstacle samples.
_CAND_X, _CAND_Y = np.cos(CANDIDATES)[:, None], np.sin(CANDIDATES)[:, None]
_R2 = (BODY + MARGIN) ** 2
#: Where a ball is tested against the sectors: its centre (no offset) and 8 points round its rim.
_RIM = np.linspace(0, 2 * math.pi, 8, endpoint=False)
_RIM_X, _RIM_Y = np.concatenate([[0.0], np.cos(_RIM)]), np.concatenate([[0.0], np.sin(_RIM)])
#: The obstacle samples are bucketed in square cells of this side (m), from the world's origin.
CELL = 0.1
#: A drawn sample is within MOUNT + RANGE (1.18 m) of the axle; each cell keeps the samples
#: within this distance of it (the 1 cm more covers rounding).
SEEN = MOUNT + RANGE + 0.01


def _seg_points(ax, ay, bx, by):
    n = max(2, math.ceil(math.hypot(bx - ax, by - ay) / SAMPLE) + 1)
    t = np.linspace(0.0, 1.0, n)
    return np.column_stack([ax + t * (bx - ax), ay + t * (by - ay)])


class Sight(NamedTuple):
    """What the view shows at a pose, as arrays in the robot frame (`RobotsEyeView.see`)."""

    #: The drawn obstacle samples (in the order of `RobotsEyeView.obst`).
    obst_x: F64
    obst_y: F64
    #: Every ball's centre, drawn or not.
    ball_x: F64
    ball_y: F64
    #: Whether each ball touches the left / right target sector (drawn if either).
    ball_left: NDArray[np.bool_]
    ball_right: NDArray[np.bool_]
    #: The samples near the robot in the left / right obstacle sector, and those drawn (either).
    near_left: NDArray[np.bool_]
    near_right: NDArray[np.bool_]
    drawn: NDArray[np.bool_]


class RobotsEyeView:
    """What the teach window draws, in the robot frame (x forward from the axle, y left).

    Obstacle samples inside the obstacle sectors and balls touching the target sectors, all within
    range.
    """

    def __init__(self, world_cfg) -> None:
        w, h = float(world_cfg.arena.width), float(world_cfg.arena.height)
        pts = []
        if getattr(world_cfg, "walls", True) is not False:
            for a, b in (((0, 0), (w, 0)), ((w, 0), (w, h)), ((w, h), (0, h)), ((0, h), (0, 0))):
                pts.append(_seg_points(*a, *b))
        for ob in world_cfg.obstacles:
            shape = getattr(ob, "shape", "disc")
            if shape == "disc":
                n = max(8, math.ceil(2 * math.pi * ob.radius / SAMPLE))
                # a, a wall's corner above, is reused for the angles round the disc.
                a = np.linspace(0, 2 * math.pi, n, endpoint=False)  # type: ignore[assignment]
                pts.append(
                    np.column_stack([ob.x + ob.radius * np.cos(a), ob.y + ob.radius * np.sin(a)])
                )
            elif shape == "segment":
                pts.append(_seg_points(*ob.start, *ob.end))
            else:
                p = list(ob.points)
                for (ax, ay), (bx, by) in zip(p, p[1:] + p[:1], strict=False):
                    pts.append(_seg_points(ax, ay, bx, by))
        self.obst = np.vstack(pts)
        self._x, self._y = self.obst[:, 0].copy(), self.obst[:, 1].copy()
        #: (i, j) -> the samples (x, y, in order) within SEEN of cell i, j; filled as visited.
        self._cells: dict[tuple[int, int], tuple[F64, F64]] = {}
        #: The rim points' offsets for the last ball radius seen: (radius, x, y).
        self._rim: tuple[float, F64, F64] = (math.nan, _RIM_X, _RIM_Y)

    def _near(self, x: float, y: float) -> tuple[F64, F64]:
        """The samples (x and y, in order) within SEEN of the cell holding (x, y)."""
        key = (math.floor(x / CELL), math.floor(y / CELL))
        near = self._cells.get(key)
        if near is None:
            lo_x, lo_y = key[0] * CELL, key[1] * CELL
            ex = np.maximum(np.maximum(lo_x - self._x, self._x - (lo_x + CELL)), 0.0)
            ey = np.maximum(np.maximum(lo_y - self._y, self._y - (lo_y + CELL)), 0.0)
            keep = ex * ex + ey * ey <= SEEN * SEEN
            near = self._cells[key] = (self._x[keep], self._y[keep])
        return near

    @staticmethod
    def _sectors(rx, ry):
        """rx, ry in the robot frame -> (in_left, in_right) masks (within range of the mount)."""
        mx, my = rx - MOUNT, ry
        d = np.hypot(mx, my)
        ang = np.arctan2(my, mx)
        near = d <= RANGE
        return near & (np.abs(ang - SENSOR_DIR) <= HALF_BEAM), near & (
            np.abs(ang + SENSOR_DIR) <= HALF_BEAM
        )

    def see(self, pose, balls: F64, ball_r: float) -> Sight:
        """What the view shows at pose (x, y, heading), from the balls' centres (n, 2) and radius.

        Only the samples near the robot are transformed, and balls and samples are tested against
        the sectors together: a sample can be drawn only within MOUNT + RANGE of the axle, and
        every point's test is its own, so what is drawn is what testing them all would draw.
        """
        x, y, th = pose
        c, s = math.cos(th), math.sin(th)
        near_x, near_y = self._near(x, y)
        n, nb = len(near_x), len(balls)
        # the samples near by, then the balls' centres, into the robot frame
        dx = np.concatenate((near_x, balls[:, 0])) - x
        dy = np.concatenate((near_y, balls[:, 1])) - y
        rx, ry = c * dx + s * dy, -s * dx + c * dy
        brx, bry = rx[n:], ry[n:]
        # a ball touches a sector if any point of its disc is inside: test centre + 8 rim points
        if self._rim[0] != ball_r:
            self._rim = (ball_r, ball_r * _RIM_X, ball_r * _RIM_Y)
        _, rim_x, rim_y = self._rim
        px = np.concatenate((rx[:n], (brx[:, None] + rim_x).ravel()))
        py = np.concatenate((ry[:n], (bry[:, None] + rim_y).ravel()))
        left, right = self._sectors(px, py)
        ol, orr = left[:n], right[:n]
        m = ol | orr
        bl = np.logical_or.reduce(left[n:].reshape(nb, 9), axis=1)
        br = np.logical_or.reduce(right[n:].reshape(nb, 9), axis=1)
        return Sight(rx[:n][m], ry[:n][m], brx, bry, bl, br, ol, orr, m)

    def look(self, pose, balls, ball_r):
        """What the view shows at pose: the drawn obstacle samples and the balls in sight.

        Returns the obstacle samples in the robot frame (n, 2), the sector each is in (n,: 0 both, 1
        left, -1 right), and for each ball touching a sector (its index, x, y, in_left, in_right).
        """
        sight = self.see(pose, np.asarray(balls, dtype=float).reshape(-1, 2), ball_r)
        ol, orr = sight.near_left[sight.drawn], sight.near_right[sight.drawn]
        obst = np.column_stack([sight.obst_x, sight.obst_y])
        obst_side = np.where(ol & orr, 0, np.where(ol, 1, -1))
        bl, br = sight.ball_left, sight.ball_right
        out_b = [
            (k, float(sight.ball_x[k]), float(sight.ball_y[k]), bool(bl[k]), bool(br[k]))
            for k in np.flatnonzero(bl | br)
        ]
        return obst, obst_side, out_b


def wrap(a: float) -> float:
    """The angle a wrapped into [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def _free(ox: F64, oy: F64, ux: F64, uy: F64) -> F64:
    """How far the body centre can go along unit vectors (ux, uy) (k, 1) past samples (ox, oy)."""
    px, py = ox - OFFSET, oy
    along = px * ux + py * uy
    perp2 = (px * px + py * py) - along * along
    hit = np.where(
        (perp2 < _R2) & (along > 0), along - np.sqrt(np.maximum(_R2 - perp2, 0.0)), np.inf
    )
    return np.minimum(np.maximum(np.minimum.reduce(hit, axis=1), 0.0), RAY_LEN)


def free_dirs(obst: np.ndarray, rel: np.ndarray) -> np.ndarray:
    """How far the body centre can go along each direction past the drawn obstacle samples.

    The body centre is (OFFSET, 0) in the robot frame; distances are at most RAY_LEN.
    """
    if not len(obst):
        return np.full(len(rel), RAY_LEN)
    if rel is CANDIDATES:
        return _free(obst[:, 0], obst[:, 1], _CAND_X, _CAND_Y)
    return _free(obst[:, 0], obst[:, 1], np.cos(rel)[:, None], np.sin(rel)[:, None])


def free_candidates(obst_x: F64, obst_y: F64) -> F64:
    """`free_dirs` along CANDIDATES, for drawn samples given as their x and y (`Sight`)."""
    if not len(obst_x):
        return np.full(len(CANDIDATES), RAY_LEN)
    return _free(obst_x, obst_y, _CAND_X, _CAND_Y)
