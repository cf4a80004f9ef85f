"""A proximity reading is 1 - d/range, computed as 1 - d * (1/range) (sensing.reading).

The multiplication must keep readings within [0, 1] for every distance up to the range (the
rounded range * (1/range) never exceeds 1), and differ from the division by a rounding at most.
"""

from __future__ import annotations

import math

import numba
from hypothesis import given
from hypothesis import strategies as st

from huntgather.kernels.constants import PRESENCE, PROXIMITY
from huntgather.kernels.sensing import reading as _reading

RANGES = st.floats(min_value=1e-3, max_value=1e3, allow_nan=False, allow_infinity=False)


@numba.njit
def reading(d, rng, output):
    return _reading(d, rng, 1.0 / rng, output == PRESENCE)  # helpers have no Python entry


@given(rng=RANGES, frac=st.floats(min_value=0.0, max_value=1.0))
def test_proximity_stays_within_zero_and_one_and_matches_the_division(rng, frac):
    d = min(frac * rng, rng)
    got = reading(d, rng, PROXIMITY)
    assert 0.0 <= got <= 1.0
    assert math.isclose(got, 1.0 - d / rng, rel_tol=0.0, abs_tol=4 * math.ulp(1.0))


@given(rng=RANGES)
def test_at_the_range_proximity_is_zero_or_a_rounding_above_and_beyond_it_zero(rng):
    assert 0.0 <= reading(rng, rng, PROXIMITY) <= math.ulp(1.0)
    assert reading(math.nextafter(rng, math.inf), rng, PROXIMITY) == 0.0
    assert reading(math.inf, rng, PROXIMITY) == 0.0
    assert reading(rng, rng, PRESENCE) == 1.0
