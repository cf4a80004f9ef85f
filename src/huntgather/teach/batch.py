"""Batched online learning: Widrow-Hoff or Perceptron updates for many networks at once.

SPEC "Training": Δw_ij = η (ζ_i − V_i) V_j with the bias θ_i as the weight of a constant input 1,
V_i = Σ_j w_ij V_j + θ_i for linear units and its Heaviside step (1 if > 0, else 0) for threshold
units; absent connections (mask False) stay 0. Each network sees its own samples in order, one
update per sample, exactly as ``huntgather.teach.rules``'s learners do in ``partial_fit``; this
module only does it for N independent networks in one compiled, parallel loop, so that studies of
many taught networks (or many learning rates) are not bound by a Python loop per sample.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from huntgather.kernels.learning import fit_batch
from huntgather.teach.checks import check_eta

F64 = NDArray[np.float64]

#: Rule names (as in ``huntgather.teach.rules.RULES``) and the kernel's code for each.
RULE_CODES: dict[str, int] = {"widrow-hoff": 0, "perceptron": 1, "perceptron-literal": 2}


class BatchFit(NamedTuple):
    """The result of a batched pass.

    Attributes:
        weights: learned weights, (N, U, I).
        bias: learned biases, (N, U).
        errors: ζ − V before each update, (N, T, U), like a learner's ``errors_``.
    """

    weights: F64
    bias: F64
    errors: F64


def _finite(name: str, a: F64) -> F64:
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} contains NaN or infinite values")
    return a


def _etas(eta: float | ArrayLike, n_nets: int) -> F64:
    """η for every network: one number for all, or one per network; each finite and > 0."""
    etas = np.asarray(eta, dtype=float)
    if etas.ndim == 0:
        etas = np.full(n_nets, float(etas))
    if etas.shape != (n_nets,):
        raise ValueError(f"eta must be a number or one per network ({n_nets},), got {etas.shape}")
    for e in etas:
        check_eta(float(e))
    return etas


def batch_partial_fit(
    weights: ArrayLike,
    bias: ArrayLike,
    inputs: ArrayLike,
    targets: ArrayLike,
    rule: str = "widrow-hoff",
    eta: float | ArrayLike = 0.01,
    mask: ArrayLike | None = None,
) -> BatchFit:
    """Apply the online rule to N networks, each over its own T samples in order.

    The inputs are left unchanged. Weights where the mask has no connection start at 0 and stay
    there, as in a learner's ``partial_fit``.

    Args:
        weights: starting weights, (N, U, I).
        bias: starting biases, (N, U).
        inputs: unit inputs V_j, (N, T, I) (for a recurrent network, the sensor readings followed
            by the previous unit outputs).
        targets: targets ζ, (N, T, U); 0/1 for the Perceptron rules.
        rule: "widrow-hoff" (linear units), "perceptron" or "perceptron-literal" (threshold).
        eta: learning rate, one for all networks or one per network (N,).
        mask: connectivity, (U, I) shared or (N, U, I); None means every connection exists.

    Returns:
        The learned weights and biases, and the error before every update.

    Raises:
        ValueError: unknown rule, shapes that disagree, non-finite values, bad η or targets.
    """
    if rule not in RULE_CODES:
        raise ValueError(f"unknown rule {rule!r}; known rules: {', '.join(RULE_CODES)}")
    w = _finite("weights", np.array(weights, dtype=np.float64, order="C"))
    if w.ndim != 3:
        raise ValueError(f"weights must be (networks, units, inputs), got shape {w.shape}")
    n_nets, n_units, n_inputs = w.shape
    b = _finite("bias", np.array(bias, dtype=np.float64, order="C"))
    x = _finite("inputs", np.ascontiguousarray(inputs, dtype=np.float64))
    z = _finite("targets", np.ascontiguousarray(targets, dtype=np.float64))
    if b.shape != (n_nets, n_units):
        raise ValueError(f"bias must be ({n_nets}, {n_units}), got shape {b.shape}")
    if x.ndim != 3 or x.shape[0] != n_nets or x.shape[2] != n_inputs:
        raise ValueError(f"inputs must be ({n_nets}, samples, {n_inputs}), got shape {x.shape}")
    if z.shape != (n_nets, x.shape[1], n_units):
        raise ValueError(
            f"targets must be ({n_nets}, {x.shape[1]}, {n_units}) (networks x samples x units), "
            f"got shape {z.shape}"
        )
    if rule != "widrow-hoff" and not np.all((z == 0.0) | (z == 1.0)):
        raise ValueError("targets must hold 0/1 values: threshold units only output 0 or 1")
    m = np.ones(w.shape, dtype=np.bool_) if mask is None else np.asarray(mask, dtype=np.bool_)
    if m.shape not in (w.shape, w.shape[1:]):
        raise ValueError(f"mask must be {w.shape[1:]} or {w.shape}, got shape {m.shape}")
    m = np.ascontiguousarray(np.broadcast_to(m, w.shape))
    w = np.where(m, w, 0.0)
    errors = np.empty_like(z)
    fit_batch(w, b, x, z, m, _etas(eta, n_nets), RULE_CODES[rule], errors)
    return BatchFit(w, b, errors)
