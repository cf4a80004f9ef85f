"""Recursive least squares for linear units: the online rule that keeps everything it was shown.

Widrow-Hoff at a person's pace remembers about the last second of a lesson: the weights follow
whatever the teacher did last. Recursive least squares (RLS) updates, one sample at a time,
to exactly the weights that fit every sample shown so far best in the least-squares sense
(with a small pull towards the starting weights, 1/delta, so that the first samples are not
over-fitted), at the cost of a (inputs + 1) square matrix per unit. A forgetting factor
lambda < 1 lets old samples fade (an effective memory of 1 / (1 - lambda) samples), for a
teacher who changes their mind. With lambda = 1 the weights after n samples are the ridge
solution

    W_n = argmin_W  sum_k |zeta_k - W x_k|^2 + |W - W_0|^2 / delta,

with x the inputs followed by a constant 1 (the bias), which the tests check against numpy.
Samples may count unequally (`partial_fit`'s sample_weight s_k multiplies each square), as in
a weighted least-squares fit.

Samples may also be marked as kept (`partial_fit`'s ``kept``): then ``coef_`` and
``intercept_`` are the fit above under one condition per unit, that its mean output over the
kept samples so far equals their mean target, c^T theta = d with c the kept samples' mean
[x, 1] and d their mean zeta. With P the unit's inverse correlation matrix (the inverse of the
objective's curvature) the condition costs one projection, exactly:

    theta_kept = theta - P c (c^T theta - d) / (c^T P c).

Teaching uses it for where the person stood still beside a ball (`teach.settings.at_rest`):
a single layer fitted to how a person slows for a ball does not quite stop there otherwise,
and a robot that does not stop does not gather. The learning itself (the error zeta - V before
each update, ``errors_``) runs on the weights without the condition.

Absent connections (the mask) stay exactly 0. It is a scikit-learn regressor, as the other
rules' learners are, and passes scikit-learn's estimator checks.
"""

from __future__ import annotations

import math
import numbers
from typing import Self

import numpy as np
from numpy.typing import ArrayLike, NDArray
from sklearn.base import RegressorMixin
from sklearn.utils.validation import _check_sample_weight

from huntgather.kernels.learning import rls_fit
from huntgather.sim.network import Network
from huntgather.teach.online_layer import ErrorTrace, OnlineLayer

__all__ = ["RecursiveLeastSquares"]

F64 = NDArray[np.float64]


class RecursiveLeastSquares(RegressorMixin, OnlineLayer):
    """Online least squares for a layer of linear units, sample by sample, in order.

    Args:
        forgetting: lambda in (0, 1]; 1 keeps every sample's weight.
        delta: the starting P = delta I; large: the data soon outweigh the starting weights.
        init: "zero", "random" (uniform in ±init_scale) or a Network to start from.
        init_scale: half-width of random initial weights.
        random_state: seed or numpy Generator for the random initial weights.
        mask: bool (units × inputs): absent connections stay 0; default the Network's mask
            (init a Network) or all present.
    """

    def __init__(
        self,
        forgetting: float = 1.0,
        delta: float = 100.0,
        init: str | Network = "zero",
        init_scale: float = 0.05,
        random_state: int | np.random.Generator | None = None,
        mask: ArrayLike | None = None,
    ) -> None:
        self.forgetting = forgetting
        self.delta = delta
        self.init = init
        self.init_scale = init_scale
        self.random_state = random_state
        self.mask = mask

    def _check_settings(self) -> None:
        """Refuse a bad forgetting factor, delta, init or init_scale, in one line.

        Settings checked once are not checked again until one changes (they are asked at every
        taught sample).
        """
        lam, delta, scale = self.forgetting, self.delta, self.init_scale
        checked = (lam, delta, self.init, scale)
        seen = getattr(self, "_checked", None)
        if seen is not None and all(a is b for a, b in zip(seen, checked, strict=True)):
            return
        if not (isinstance(lam, numbers.Real) and 0.0 < lam <= 1.0):
            raise ValueError(f"forgetting (lambda) must be in (0, 1], got {lam!r}")
        if not (isinstance(delta, numbers.Real) and math.isfinite(delta) and delta > 0):
            raise ValueError(f"delta must be a finite number > 0, got {delta!r}")
        if not (isinstance(self.init, Network) or self.init in ("zero", "random")):
            raise ValueError(f"init must be 'zero', 'random' or a Network, got {self.init!r}")
        if not (isinstance(scale, numbers.Real) and 0 <= scale < math.inf):
            raise ValueError(f"init_scale must be a finite number >= 0, got {scale!r}")
        self._checked = checked

    def _initialise(self, n_units: int, n_inputs: int) -> None:
        shape = (n_units, n_inputs)
        if isinstance(self.init, Network):
            coef, intercept = self.init.weights.copy(), self.init.bias.copy()
            if coef.shape != shape:
                raise ValueError(f"init network has weights {coef.shape}, data needs {shape}")
            mask = self.init.mask.copy() if self.mask is None else np.asarray(self.mask, bool)
        elif self.init == "random":
            rng = np.random.default_rng(self.random_state)
            coef = rng.uniform(-self.init_scale, self.init_scale, shape)
            intercept = rng.uniform(-self.init_scale, self.init_scale, n_units)
            mask = np.ones(shape, bool) if self.mask is None else np.asarray(self.mask, bool)
        else:
            coef, intercept = np.zeros(shape), np.zeros(n_units)
            mask = np.ones(shape, bool) if self.mask is None else np.asarray(self.mask, bool)
        if mask.shape != shape:
            raise ValueError(f"mask must be {shape} (units x inputs), got {mask.shape}")
        self.mask_ = mask
        # The least-squares weights; coef_ and intercept_ are these until a sample is kept.
        self._w, self._b = np.where(mask, coef, 0.0), np.asarray(intercept, dtype=float)
        self.coef_, self.intercept_ = self._w, self._b
        # One P per unit, over its inputs and the bias; absent inputs are never seen by it.
        self.p_ = np.repeat(np.eye(n_inputs + 1)[None] * float(self.delta), n_units, axis=0)
        # The kept samples' sums of [x, 1] and of zeta, and how many there were.
        self._kept_x, self._kept_z = np.zeros(n_inputs + 1), np.zeros(n_units)
        self.n_kept_ = 0
        self.n_updates_ = 0
        self._trace = ErrorTrace(n_units)
        self.errors_: F64 = self._trace.add(np.zeros((0, n_units)))

    def partial_fit(
        self,
        X: ArrayLike,
        y: ArrayLike,
        sample_weight: ArrayLike | None = None,
        kept: ArrayLike | None = None,
    ) -> Self:
        """Update on each (x, zeta) pair in order; weights are made on first use.

        Args:
            X: (n_samples, inputs) unit inputs. Zero samples only create the weights.
            y: (n_samples, units) targets zeta, or (n_samples,) for one unit.
            sample_weight: (n_samples,) how much each sample counts in the squares summed,
                finite and >= 0 (scikit-learn's name; a sample of weight 0 is not learned, and
                one of weight 2 counts as that sample shown twice); default 1 each.
            kept: (n_samples,) bool: the samples whose mean target the fit must give exactly
                (see the module's docstring); default none.
        """
        x, z = self._validate(X, y, 0)
        self._learn(x, z, self._weights(sample_weight, x))
        if kept is not None or self.n_kept_:  # the condition holds after every update
            self._keep(x, z, np.zeros(len(x), bool) if kept is None else kept)
        return self

    def _keep(self, x: F64, z: F64, kept: ArrayLike) -> None:
        """Count the kept samples in, and make coef_ and intercept_ the fit that keeps them."""
        keep = np.asarray(kept)
        if keep.shape != (len(x),) or keep.dtype != np.bool_:
            raise ValueError(f"kept must be {len(x)} booleans, one per sample")
        if keep.any():
            self._kept_x[:-1] += x[keep].sum(axis=0)
            self._kept_x[-1] += keep.sum()
            self._kept_z += z[keep].sum(axis=0)
            self.n_kept_ += int(keep.sum())
        if not self.n_kept_:
            return
        c, d = self._kept_x / self.n_kept_, self._kept_z / self.n_kept_
        coef, intercept = self._w.copy(), self._b.copy()
        for u in range(len(intercept)):
            cu = c * np.append(self.mask_[u], True)  # absent inputs take no part
            theta = np.append(self._w[u], self._b[u])
            pc = self.p_[u] @ cu
            theta -= pc * ((cu @ theta - d[u]) / (cu @ pc))
            coef[u], intercept[u] = theta[:-1], theta[-1]
        self.coef_, self.intercept_ = coef, intercept

    def fit(self, X: ArrayLike, y: ArrayLike, sample_weight: ArrayLike | None = None) -> Self:
        """Start again from the initial weights and take one pass over the data."""
        for attr in [a for a in self.__dict__ if a.endswith("_") and not a.startswith("__")]:
            del self.__dict__[attr]
        x, z = self._validate(X, y, 1)
        self._learn(x, z, self._weights(sample_weight, x))
        return self

    @staticmethod
    def _weights(sample_weight: ArrayLike | None, x: F64) -> F64:
        """sample_weight checked: one finite number >= 0 per sample (default 1 each)."""
        if sample_weight is None:
            return np.ones(len(x))
        if isinstance(sample_weight, numbers.Number):  # one for all, as scikit-learn takes it
            return _check_sample_weight(
                sample_weight, x, dtype=np.float64, ensure_non_negative=True
            )
        weight = np.asarray(sample_weight, dtype=float)
        if weight.shape != (len(x),) or not (np.isfinite(weight) & (weight >= 0)).all():
            raise ValueError(f"sample_weight must be {len(x)} finite numbers >= 0")
        if len(x) and not weight.any():
            raise ValueError("sample_weight is zero for every sample: nothing to learn")
        return weight

    def _learn(self, x: F64, z: F64, weight: F64 | None = None) -> None:
        errors = np.empty_like(z)
        rls_fit(
            self._w,
            self._b,
            self.p_,
            self.mask_,
            x,
            z,
            float(self.forgetting),
            np.ones(len(x)) if weight is None else weight,
            errors,
        )
        self.n_updates_ += len(x)
        self.errors_ = self._trace.add(errors)

    def predict(self, X: ArrayLike) -> F64:
        """Unit outputs V = W x + theta, (n_samples, units) (or (n_samples,) for one unit)."""
        return self._net_input(X)
