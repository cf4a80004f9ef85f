"""Where dynamic discs are at a given time, in closed form.

Objects move with a constant velocity and bounce off the arena walls, or follow a closed loop of
waypoints at constant speed (SPEC "The world"). Positions are computed from the time alone, not
integrated, so they are exact and the same however a run is cut into steps.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

STATIC, BOUNCE, WAYPOINTS = 0, 1, 2


def fold(u: NDArray[np.float64], low: NDArray[np.float64], high: NDArray[np.float64]) -> NDArray:
    """Reflect free motion u into [low, high], as a ball bouncing between two walls."""
    span = np.maximum(high - low, 1e-12)
    w = np.mod(u - low, 2.0 * span)
    return low + np.where(w <= span, w, 2.0 * span - w)


@dataclass(frozen=True)
class DiscArrays:
    """A padded set of discs per world: leading axis worlds, second axis objects.

    Attributes:
        x0, y0: positions at time 0, shape (B, N).
        r: radii, (B, N).
        on: which entries are real objects, (B, N).
        kind: STATIC, BOUNCE or WAYPOINTS, (B, N).
        vx, vy: velocities for BOUNCE, (B, N).
        wp: waypoint loops for WAYPOINTS, (B, N, K, 2), padded by repeating the first point.
        wp_cum: cumulative loop length at each waypoint, (B, N, K + 1).
        speed: loop speed, (B, N).
    """

    x0: NDArray[np.float64]
    y0: NDArray[np.float64]
    r: NDArray[np.float64]
    on: NDArray[np.bool_]
    kind: NDArray[np.int8]
    vx: NDArray[np.float64]
    vy: NDArray[np.float64]
    wp: NDArray[np.float64]
    wp_cum: NDArray[np.float64]
    speed: NDArray[np.float64]

    @cached_property
    def dynamic(self) -> bool:
        """Whether any disc moves."""
        return bool(np.any(self.kind[self.on] != STATIC))

    def positions(
        self, t: float, width: NDArray[np.float64], height: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Disc centres at time t, for arenas of the given widths and heights (B,)."""
        if not self.dynamic:
            return self.x0, self.y0
        w, h = width[:, None], height[:, None]
        bx = fold(self.x0 + self.vx * t, self.r, w - self.r)
        by = fold(self.y0 + self.vy * t, self.r, h - self.r)
        x = np.where(self.kind == BOUNCE, bx, self.x0)
        y = np.where(self.kind == BOUNCE, by, self.y0)
        if np.any(self.kind == WAYPOINTS):
            wx, wy = self._along_loop(t)
            x = np.where(self.kind == WAYPOINTS, wx, x)
            y = np.where(self.kind == WAYPOINTS, wy, y)
        return x, y

    def _along_loop(self, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        total = np.maximum(self.wp_cum[..., -1], 1e-12)
        s = np.mod(self.speed * t, total)
        # Index of the leg each disc is on: the last waypoint whose cumulative length <= s.
        k = np.sum(self.wp_cum[..., 1:-1] <= s[..., None], axis=-1)
        start = np.take_along_axis(self.wp, k[..., None, None], axis=-2)[..., 0, :]
        nxt = np.take_along_axis(self.wp, ((k + 1) % self.wp.shape[-2])[..., None, None], -2)
        nxt = nxt[..., 0, :]
        c0 = np.take_along_axis(self.wp_cum, k[..., None], axis=-1)[..., 0]
        c1 = np.take_along_axis(self.wp_cum, (k + 1)[..., None], axis=-1)[..., 0]
        frac = np.where(c1 > c0, (s - c0) / np.maximum(c1 - c0, 1e-12), 0.0)
        return (
            start[..., 0] + frac * (nxt[..., 0] - start[..., 0]),
            start[..., 1] + frac * (nxt[..., 1] - start[..., 1]),
        )
