"""Episode metrics: times rounded to 9 decimals exactly as round(value, 9) rounds them."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st

from huntgather.sim.episode import rounded
from huntgather.sim.robot import DT


def same(a: float, b: float) -> bool:
    """Equal, with the same sign (so -0.0 and 0.0 differ), or both NaN."""
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


@given(st.floats())
def test_rounded_is_round_to_nine_decimals(value):
    assert same(rounded(value), round(value, 9))


@given(st.integers(0, 10**7), st.integers(0, 50))
def test_sums_of_steps_round_as_round_does(steps, added):
    """The metrics' times: steps times DT, and DT added up step by step."""
    total = 0.0
    for _ in range(added):
        total += DT
    for value in (steps * DT, total, -steps * DT, float(steps)):
        assert same(rounded(value), round(value, 9))


def test_whole_numbers_and_zeros_keep_their_sign():
    for value in (0.0, -0.0, 10.0, -3.0, 2.0**60, math.inf, -math.inf):
        assert same(rounded(value), round(value, 9))
