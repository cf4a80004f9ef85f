"""Whether a demonstrated sensor-to-motor mapping is linearly separable (paper §5).

The paper argues that a single layer suffices because the mapping a teacher shows is linearly
separable unit by unit. For one threshold unit, the samples are separable exactly when some
weights w and bias b put every sample on its own side with a margin:

    (2 z_i - 1) (w . x_i + b) >= 1   for every sample i,

a linear-programming feasibility problem (the margin 1 only fixes the scale). When it is not
feasible, the least total violation (the sum of slacks s_i >= 0 added to the left-hand side)
says how far from separable the samples are, and how many samples must be dropped at most.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import sparse
from scipy.optimize import linprog

F64 = NDArray[np.float64]


@dataclass(frozen=True)
class Separation:
    """The verdict for one unit.

    Attributes:
        separable: whether some hyperplane separates the samples (zero violation).
        violation: the least sum of slacks over all hyperplanes (0 when separable).
        wrong: samples on the wrong side of (or on) that hyperplane: an upper bound on the
            fewest any hyperplane gets wrong (finding that fewest exactly is NP-hard).
        samples: distinct (input, target) samples considered.
        conflicts: inputs shown with both targets (no rule at all can fit them).
        weights, bias: the hyperplane found.
    """

    separable: bool
    violation: float
    wrong: int
    samples: int
    conflicts: int
    weights: F64
    bias: float


def _distinct(x: F64, z: NDArray) -> tuple[F64, F64, int]:
    """Unique (input, target) pairs, and how many inputs carry both targets."""
    rows = np.unique(np.column_stack([x, z]), axis=0)
    xs, zs = rows[:, :-1], rows[:, -1]
    _, counts = np.unique(xs, axis=0, return_counts=True)
    return xs, zs, int(np.sum(counts > 1))


def separate(x: F64, z: NDArray, tol: float = 1e-7) -> Separation:
    """Find the hyperplane of least violation for 0/1 targets z (n,) of inputs x (n, d)."""
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    if x.ndim != 2 or z.shape != (x.shape[0],):
        raise ValueError(f"inputs must be (n, d) and targets (n,), got {x.shape} and {z.shape}")
    if not np.all((z == 0) | (z == 1)):
        raise ValueError("targets must be 0 or 1")
    xs, zs, conflicts = _distinct(x, z)
    n, d = xs.shape
    sign = 2.0 * zs - 1.0
    if np.all(sign == sign[0]):
        w, b = np.zeros(d), float(sign[0])
        return Separation(True, 0.0, 0, n, conflicts, w, b)
    # Variables: w (d, free), b (free), s (n, >= 0). Minimise sum(s) subject to
    # -sign_i (w . x_i + b) - s_i <= -1.
    cost = np.concatenate([np.zeros(d + 1), np.ones(n)])
    a_ub = sparse.hstack(
        [sparse.csr_matrix(-sign[:, None] * np.column_stack([xs, np.ones(n)])), -sparse.eye(n)]
    ).tocsr()
    b_ub = -np.ones(n)
    bounds = [(None, None)] * (d + 1) + [(0, None)] * n
    res = linprog(cost, A_ub=a_ub, b_ub=b_ub, bounds=bounds, method="highs")
    if res.status != 0:
        raise RuntimeError(f"the separability LP did not solve: {res.message}")
    w, b = res.x[:d], float(res.x[d])
    violation = float(max(res.fun, 0.0))
    wrong = int(np.sum((xs @ w + b > 0) != (zs == 1)))
    return Separation(violation <= tol, violation, wrong, n, conflicts, w, b)


def separate_units(x: F64, zeta: F64) -> list[Separation]:
    """One verdict per unit for targets zeta (n, units)."""
    zeta = np.asarray(zeta, dtype=float)
    return [separate(x, zeta[:, i]) for i in range(zeta.shape[1])]
