"""Student-t confidence intervals for means (used by huntgather.evaluation).

The t quantile is scipy's inverse of Student's t distribution (`scipy.special.stdtrit`), imported
on first use: ``scipy.special`` loads in a fifth of the time ``scipy.stats`` takes, and a command
that never summarises an evaluation does not load it at all.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence

import numpy as np


@functools.lru_cache(maxsize=256)
def t_quantile(p: float, df: float) -> float:
    """The p-quantile of Student's t with df > 0 degrees of freedom (remembered, since a
    summary asks for the same one for every metric)."""
    if not 0.0 < p < 1.0 or not df > 0:
        raise ValueError(f"expected 0 < p < 1 and df > 0, got p={p!r}, df={df!r}")
    from scipy.special import stdtrit

    return float(stdtrit(df, p))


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
