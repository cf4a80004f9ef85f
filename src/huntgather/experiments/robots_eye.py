"""The robot's-eye view: what the teaching window shows of the world in its robot view.

The window fogs the map and draws only what the robot can sense: the parts of obstacles and
walls inside the two obstacle sectors, and the balls touching the two target sectors, within
the sensors' range (apex at the front mount, 0.18 m ahead of the axle; beams 60 degrees wide at
+-15 degrees; range 1 m: the paper's robot). `RobotsEyeView.look` computes exactly that from the
world: obstacle boundaries sampled every 2 cm (discs, polygon edges, segments, arena walls), a
sample drawn if it lies inside an obstacle sector; a ball drawn whole if any part of it lies
inside a target sector, labelled with the sectors it touches. The scripted people (`people`)
decide from this view alone. Positions are in the robot frame: x forward from the axle, y left.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["CANDIDATES", "REACH", "RobotsEyeView", "free_dirs", "wrap"]

BODY, MARGIN, RAY_LEN = 0.10, 0.03, 1.0
OFFSET, REACH = 0.08, 0.18  # body centre ahead of the axle; front = axle + 0.18
MOUNT = 0.18  # sensor apex ahead of the axle
SENSOR_DIR, HALF_BEAM, RANGE = math.radians(15.0), math.radians(30.0), 1.0
SAMPLE = 0.02
CANDIDATES = np.radians(np.arange(-90, 91, 15))


def _seg_points(ax, ay, bx, by):
    n = max(2, math.ceil(math.hypot(bx - ax, by - ay) / SAMPLE) + 1)
    t = np.linspace(0.0, 1.0, n)
    return np.column_stack([ax + t * (bx - ax), ay + t * (by - ay)])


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

    def look(self, pose, balls, ball_r):
        """What the view shows at pose: the drawn obstacle samples and the balls in sight.

        Returns the obstacle samples in the robot frame (n, 2), the sector each is in (n,: 0 both, 1
        left, -1 right), and for each ball touching a sector (its index, x, y, in_left, in_right).
        """
        x, y, th = pose
        c, s = math.cos(th), math.sin(th)
        dx, dy = self.obst[:, 0] - x, self.obst[:, 1] - y
        quick = (np.abs(dx) < 1.3) & (np.abs(dy) < 1.3)
        dx, dy = dx[quick], dy[quick]
        rx, ry = c * dx + s * dy, -s * dx + c * dy
        L, R = self._sectors(rx, ry)
        m = L | R
        obst = np.column_stack([rx[m], ry[m]])
        obst_side = np.where(L[m] & R[m], 0, np.where(L[m], 1, -1))
        out_b = []
        if len(balls):
            bdx, bdy = balls[:, 0] - x, balls[:, 1] - y
            brx, bry = c * bdx + s * bdy, -s * bdx + c * bdy
            # a ball touches a sector if any point of its disc is inside: test centre + 8 rim points
            a = np.linspace(0, 2 * math.pi, 8, endpoint=False)
            px = np.concatenate([brx[:, None], brx[:, None] + ball_r * np.cos(a)[None]], 1)
            py = np.concatenate([bry[:, None], bry[:, None] + ball_r * np.sin(a)[None]], 1)
            bl, br = self._sectors(px, py)
            bl, br = bl.any(1), br.any(1)
            for k in np.flatnonzero(bl | br):
                out_b.append((k, float(brx[k]), float(bry[k]), bool(bl[k]), bool(br[k])))
        return obst, obst_side, out_b


def wrap(a: float) -> float:
    """The angle a wrapped into [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def free_dirs(obst: np.ndarray, rel: np.ndarray) -> np.ndarray:
    """How far the body centre can go along each direction past the drawn obstacle samples.

    The body centre is (OFFSET, 0) in the robot frame; distances are at most RAY_LEN.
    """
    out = np.full(len(rel), RAY_LEN)
    if not len(obst):
        return out
    px, py = obst[:, 0] - OFFSET, obst[:, 1]
    ux, uy = np.cos(rel)[:, None], np.sin(rel)[:, None]
    along = px[None] * ux + py[None] * uy
    perp2 = (px * px + py * py)[None] - along * along
    R2 = (BODY + MARGIN) ** 2
    hit = np.where((perp2 < R2) & (along > 0), along - np.sqrt(np.maximum(R2 - perp2, 0.0)), np.inf)
    return np.clip(hit.min(axis=1), 0.0, RAY_LEN)
