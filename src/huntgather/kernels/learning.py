"""Online learning for many independent single-layer networks at once, in parallel.

Each network sees its own samples in order, one update per sample, with the rule
Δw_ij = η (ζ_i − V_i) V_j and the bias as the weight of a constant input 1; absent
connections (mask False) stay 0. Arrays only: the rule codes are given by the caller
(``huntgather.teach.batch``).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def fit_batch(w, b, x, z, mask, eta, rule, errors):
    """Update w (N, U, I) and b (N, U) in place over x (N, T, I), z (N, T, U).

    eta (N,) is each network's rate; rule 0 is Widrow-Hoff, 1 the Perceptron rule, 2 its literal
    form; errors (N, T, U) receives zeta - V before each update.
    """
    n_nets, n_samples, n_inputs = x.shape
    n_units = z.shape[2]
    for n in prange(n_nets):
        step_size = eta[n]
        for t in range(n_samples):
            for u in range(n_units):
                act = 0.0
                for i in range(n_inputs):
                    act += w[n, u, i] * x[n, t, i]
                act += b[n, u]
                out = act if rule == 0 else (1.0 if act > 0.0 else 0.0)
                err = z[n, t, u] - out
                errors[n, t, u] = err
                if rule == 2:
                    step = step_size * z[n, t, u] if err != 0.0 else 0.0
                else:
                    step = step_size * err
                for i in range(n_inputs):
                    if mask[n, u, i]:
                        w[n, u, i] += step * x[n, t, i]
                b[n, u] += step


@njit(cache=True)
def rls_fit(coef, intercept, p, mask, x, z, lam, weight, errors):
    """Recursive least squares over x (T, I) and z (T, U), sample by sample, in place.

    coef (U, I) and intercept (U,) are each unit's weights; p (U, I + 1, I + 1) its inverse
    correlation matrix over its present inputs and the bias (mask (U, I)); lam the forgetting
    factor; weight (T,) how much each sample counts (>= 0; a sample of weight s counts as s
    samples of weight 1, and one of weight 0 is not learned); errors (T, U) receives zeta - V
    before each update.
    """
    n_samples, n_inputs = x.shape
    n_units = z.shape[1]
    m = n_inputs + 1
    xu = np.empty(m)
    px = np.empty(m)
    for t in range(n_samples):
        for u in range(n_units):
            act = intercept[u]
            for i in range(n_inputs):
                xu[i] = x[t, i] if mask[u, i] else 0.0
                act += coef[u, i] * x[t, i]
            xu[n_inputs] = 1.0
            err = z[t, u] - act
            errors[t, u] = err
            if weight[t] == 0.0:  # not shown: nothing learned, nothing forgotten
                continue
            denom = lam / weight[t]
            for i in range(m):
                s = 0.0
                for j in range(m):
                    s += p[u, i, j] * xu[j]
                px[i] = s
                denom += xu[i] * s
            for i in range(n_inputs):
                if mask[u, i]:
                    coef[u, i] += px[i] / denom * err
            intercept[u] += px[n_inputs] / denom * err
            for i in range(m):
                gi = px[i] / denom
                for j in range(m):
                    p[u, i, j] = (p[u, i, j] - gi * px[j]) / lam
