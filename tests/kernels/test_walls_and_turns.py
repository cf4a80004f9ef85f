"""The shortcuts of the step loop against the general code they stand in for.

A walled arena's walls are its box (sectors.box_distance, bodies.box_overlaps), not four
segments; a step's small half-turn goes through a series (kinematics.half_turn), not libm. Each
must give what the general code gives: the segment tests on the four walls, and math.sin/cos.
"""

from __future__ import annotations

import math

import numba
from hypothesis import given
from hypothesis import strategies as st

from huntgather.kernels.bodies import box_overlaps
from huntgather.kernels.kinematics import SMALL_TURN, half_turn
from huntgather.kernels.sectors import box_distance, sector_segment

W, H = 4.0, 3.0
WALLS = ((0.0, 0.0, W, 0.0), (W, 0.0, W, H), (W, H, 0.0, H), (0.0, H, 0.0, 0.0))


@numba.njit
def _box(px, py, urx, ury, ulx, uly, cut):
    return box_distance(px, py, urx, ury, ulx, uly, W, H, cut)


@numba.njit
def _segment(px, py, urx, ury, ulx, uly, ax, ay, bx, by, cut):
    return sector_segment(px, py, urx, ury, ulx, uly, ax, ay, bx, by, cut)


@numba.njit
def _overlaps(cx, cy, rb):
    return box_overlaps(cx, cy, rb, W, H)


@numba.njit
def _turn(h):
    return half_turn(h)


def _segment_distance(cx: float, cy: float, wall: tuple[float, ...]) -> float:
    ax, ay, bx, by = wall
    ex, ey = bx - ax, by - ay
    t = min(max(((cx - ax) * ex + (cy - ay) * ey) / (ex * ex + ey * ey), 0.0), 1.0)
    return math.hypot(ax + t * ex - cx, ay + t * ey - cy)


inside = st.tuples(st.floats(1e-6, W - 1e-6), st.floats(1e-6, H - 1e-6))
angle = st.floats(-math.pi, math.pi)


@given(inside, angle, st.floats(0.01, math.pi - 1e-6), st.floats(0.05, 10.0))
def test_box_distance_is_the_closest_of_the_four_wall_segments(p, heading, beam, cut) -> None:
    px, py = p
    right, left = heading - beam / 2, heading + beam / 2
    rays = (math.cos(right), math.sin(right), math.cos(left), math.sin(left))
    walls = min(_segment(px, py, *rays, *wall, math.inf) for wall in WALLS)
    box = _box(px, py, *rays, cut)
    if walls > cut:
        assert box > cut  # (pruned or further: either reads as beyond the cutoff)
    else:
        assert math.isclose(box, walls, rel_tol=1e-12, abs_tol=1e-12)


@given(st.floats(-1.0, W + 1.0), st.floats(-1.0, H + 1.0), st.floats(0.01, 0.5))
def test_box_overlap_is_an_overlap_with_a_wall_segment(cx, cy, rb) -> None:
    gap = min(_segment_distance(cx, cy, wall) for wall in WALLS)
    if abs(gap - rb) > 1e-12:  # (exact ties may round either way)
        assert _overlaps(cx, cy, rb) == (gap < rb)


@given(st.floats(-3 * SMALL_TURN, 3 * SMALL_TURN))
def test_half_turn_gives_libm_sin_and_cos(h) -> None:
    sinc, sin_h, cos_h = _turn(h)
    assert math.isclose(sin_h, math.sin(h), rel_tol=4e-16, abs_tol=1e-300)
    assert math.isclose(cos_h, math.cos(h), rel_tol=4e-16)
    if h != 0.0:
        assert math.isclose(sinc, math.sin(h) / h, rel_tol=4e-16)
    else:
        assert sinc == 1.0
