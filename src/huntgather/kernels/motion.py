"""Where a disc is at time t, in closed form (SPEC "The world": dynamic objects).

A disc is static, moves with a constant velocity and bounces off the arena walls, or follows a
closed loop of waypoints at constant speed. Positions come from the time alone, not from
integration, so they are exact and the same however a run is cut into steps.
"""

from __future__ import annotations

import numpy as np

from huntgather.kernels.constants import BOUNCE, WAYPOINTS
from huntgather.kernels.jit import helper, kernel
from huntgather.kernels.layout import DiscSet


@helper
def fold(u: float, low: float, high: float) -> float:
    """Reflect free motion u into [low, high], as a ball bouncing between two walls."""
    span = max(high - low, 1e-12)
    w = (u - low) % (2.0 * span)
    return low + (w if w <= span else 2.0 * span - w)


@helper
def along_loop(d: DiscSet, b: int, j: int, t: float) -> tuple[float, float]:
    """Where disc j of world b is at time t on its closed loop of waypoints (constant speed)."""
    n = d.wp.shape[2]
    cum = d.cum[b, j]
    total = max(cum[n], 1e-12)
    s = (d.speed[b, j] * t) % total
    # The leg the disc is on: the last waypoint whose cumulative length is at most s.
    leg = 0
    for m in range(1, n):
        if cum[m] <= s:
            leg += 1
    nxt = (leg + 1) % n
    c0, c1 = cum[leg], cum[leg + 1]
    frac = (s - c0) / max(c1 - c0, 1e-12) if c1 > c0 else 0.0
    x0, y0 = d.wp[b, j, leg, 0], d.wp[b, j, leg, 1]
    return x0 + frac * (d.wp[b, j, nxt, 0] - x0), y0 + frac * (d.wp[b, j, nxt, 1] - y0)


@helper
def locate(
    d: DiscSet, b: int, t: float, width: float, height: float, out_x: np.ndarray, out_y: np.ndarray
) -> None:
    """Centres of every disc of world b at time t, into out_x and out_y (N,)."""
    for j in range(d.x0.shape[1]):
        kind = d.kind[b, j]
        if kind == BOUNCE:
            r = d.r[b, j]
            out_x[j] = fold(d.x0[b, j] + d.vx[b, j] * t, r, width - r)
            out_y[j] = fold(d.y0[b, j] + d.vy[b, j] * t, r, height - r)
        elif kind == WAYPOINTS:
            out_x[j], out_y[j] = along_loop(d, b, j, t)
        else:
            out_x[j], out_y[j] = d.x0[b, j], d.y0[b, j]


@kernel
def positions(d: DiscSet, t: float, wf: np.ndarray, out_x: np.ndarray, out_y: np.ndarray) -> None:
    """Centres of every disc of every world at time t, into out_x, out_y (B, N).

    wf: arena sizes (B, 2), width and height.
    """
    for b in range(d.x0.shape[0]):
        locate(d, b, t, wf[b, 0], wf[b, 1], out_x[b], out_y[b])
