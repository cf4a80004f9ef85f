"""Plane geometry for Python-side checks (placing random objects, analysing runs).

The simulator's own geometry (sensor sectors, body overlap) is compiled, in huntgather.kernels.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

#: Numbers or arrays of them, which broadcast.
Array = NDArray[np.float64] | float


def point_segment_distance(
    px: Array, py: Array, ax: Array, ay: Array, bx: Array, by: Array
) -> Array:
    """Distance from points to segments a-b (segments of non-zero length), broadcasting."""
    ex, ey = bx - ax, by - ay
    t = ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey)
    t = np.clip(t, 0.0, 1.0)
    distance: Array = np.hypot(ax + t * ex - px, ay + t * ey - py)
    return distance
