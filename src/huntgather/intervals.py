"""Student-t confidence intervals for means, without scipy (used by huntgather.evaluation).

The t quantile comes from the regularised incomplete beta function (a continued fraction,
modified Lentz) by bisection, solving central and outer quantiles on the side that keeps every
digit.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence

import numpy as np

_MAX_TERMS = 100_000


def _betacf(a: float, b: float, x: float) -> float:
    """Continued fraction of the incomplete beta function (modified Lentz)."""
    tiny = 1e-300
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, _MAX_TERMS):
        for aa in (
            m * (b - m) * x / ((a - 1.0 + 2 * m) * (a + 2 * m)),
            -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 1.0 + 2 * m)),
        ):
            d = 1.0 + aa * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + aa / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-15:
            return h
    raise ArithmeticError(f"incomplete beta did not converge for a={a}, b={b}, x={x}")


def _betainc(a: float, b: float, x: float) -> float:
    """The regularised incomplete beta function I_x(a, b)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    log_front = (
        math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)
    )
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(log_front) * _betacf(a, b, x) / a
    return 1.0 - math.exp(log_front) * _betacf(b, a, 1.0 - x) / b


def _tail_and_centre(t: float, df: float) -> tuple[float, float]:
    """P(T > t) and P(0 < T < t) for Student's t, t >= 0, each without cancellation."""
    x = df / (df + t * t)
    if x > 0.5:
        centre = 0.5 * _betainc(0.5, df / 2.0, t * t / (df + t * t))
        return 0.5 - centre, centre
    tail = 0.5 * _betainc(df / 2.0, 0.5, x)
    return tail, 0.5 - tail


@functools.lru_cache(maxsize=256)
def t_quantile(p: float, df: float) -> float:
    """The p-quantile of Student's t with df > 0 degrees of freedom (bisection; remembered,
    since a summary asks for the same one for every metric).

    Central quantiles are solved on P(0 < T < t) = p − 1/2 and outer ones on P(T > t) = 1 − p,
    so that neither loses digits to cancellation.
    """
    if not 0.0 < p < 1.0 or not df > 0:
        raise ValueError(f"expected 0 < p < 1 and df > 0, got p={p!r}, df={df!r}")
    if p < 0.5:
        return -t_quantile(1.0 - p, df)
    if p == 0.5:
        return 0.0
    central = p < 0.75
    goal = p - 0.5 if central else 1.0 - p

    def short(t: float) -> bool:
        tail, centre = _tail_and_centre(t, df)
        return centre < goal if central else tail > goal

    lo, hi = 0.0, 1.0
    while short(hi):
        lo, hi = hi, 2.0 * hi
    while hi - lo > 4e-16 * hi:
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        lo, hi = (mid, hi) if short(mid) else (lo, mid)
    return 0.5 * (lo + hi)


def confidence_interval(values: Sequence[float], level: float = 0.95) -> tuple[float, float]:
    """Two-sided Student-t interval for the mean: mean ± t_{(1+level)/2, n−1} · s / √n.

    NaN ends for fewer than two values, where the sample spread is undefined.
    """
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must be between 0 and 1, got {level!r}")
    x = np.asarray(values, dtype=float)
    if x.size < 2:
        return math.nan, math.nan
    mean = float(x.mean())
    half = t_quantile(0.5 + level / 2.0, x.size - 1) * float(x.std(ddof=1)) / math.sqrt(x.size)
    return mean - half, mean + half
