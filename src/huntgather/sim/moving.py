"""Where dynamic discs are at a given time, in closed form.

Objects move with a constant velocity and bounce off the arena walls, or follow a closed loop of
waypoints at constant speed (SPEC "The world"). Positions are computed from the time alone, not
integrated, so they are exact and the same however a run is cut into steps. The arithmetic is
the compiled kernel in kernels/motion.py; this module holds the arrays.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from huntgather.kernels import motion as kernel
from huntgather.kernels.constants import BOUNCE, STATIC, WAYPOINTS
from huntgather.kernels.layout import DiscSet

__all__ = ["BOUNCE", "STATIC", "WAYPOINTS", "DiscArrays"]


@dataclass(frozen=True)
class DiscArrays:
    """A padded set of discs per world: leading axis worlds, second axis objects.

    Real discs come first in each world; the rest is padding (on False).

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

    @cached_property
    def arrays(self) -> DiscSet:
        """The same arrays as the kernels take them, shared, not copied.

        In-place changes therefore show through.
        """
        return DiscSet(
            self.x0, self.y0, self.r, self.kind, self.vx, self.vy, self.wp, self.wp_cum,
            self.speed,
        )  # fmt: skip

    @cached_property
    def moving(self) -> NDArray[np.bool_]:
        """Whether any disc of each world moves, (B,)."""
        moving: NDArray[np.bool_] = np.any(self.on & (self.kind != STATIC), axis=1)
        return moving

    def positions(
        self, t: float, width: NDArray[np.float64], height: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Disc centres at time t, for arenas of the given widths and heights (B,)."""
        if not self.dynamic:
            return self.x0, self.y0
        x, y = np.empty(self.x0.shape), np.empty(self.x0.shape)
        arena = np.stack([width, height], axis=1).astype(float)
        kernel.positions(self.arrays, float(t), arena, x, y)
        return x, y
