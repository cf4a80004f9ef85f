"""Confidence intervals: Student-t for means, Wilson score for proportions.

A proportion (the share of worlds without a collision, of runs that show a failure) takes the
Wilson interval: it stays inside [0, 1], and it has width when none or all of the worlds count,
where mean ± t·s/√n shrinks to a point and would claim a certainty that 50 worlds cannot give.

The quantiles are scipy's (`scipy.special.stdtrit`, `ndtri`), imported on first use:
``scipy.special`` loads in a fifth of the time ``scipy.stats`` takes, and a command that never
summarises an evaluation does not load it at all.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray


@functools.lru_cache(maxsize=256)
def t_quantile(p: float, df: float) -> float:
    """The p-quantile of Student's t with df > 0 degrees of freedom.

    Remembered, since a summary asks for the same one for every metric.
    """
    if not 0.0 < p < 1.0 or not df > 0:
        raise ValueError(f"expected 0 < p < 1 and df > 0, got p={p!r}, df={df!r}")
    from scipy.special import stdtrit

    return float(stdtrit(df, p))


def confidence_interval(
    values: Sequence[float] | NDArray[np.float64], level: float = 0.95
) -> tuple[float, float]:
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


def wilson_interval(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Two-sided Wilson score interval for a proportion of k successes in n trials.

    NaN ends when there are no trials.
    """
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must be between 0 and 1, got {level!r}")
    if not 0 <= k <= n:
        raise ValueError(f"expected 0 <= k <= n, got k={k!r}, n={n!r}")
    if n == 0:
        return math.nan, math.nan
    from scipy.special import ndtri

    z = float(ndtri(0.5 + level / 2.0))
    p, z2 = k / n, z * z
    scale = 1.0 + z2 / n
    mid = (p + z2 / (2 * n)) / scale
    half = z * math.sqrt(p * (1.0 - p) / n + z2 / (4 * n * n)) / scale
    low = 0.0 if k == 0 else max(0.0, mid - half)  # (exact ends where rounding is not)
    return low, 1.0 if k == n else min(1.0, mid + half)
