"""One layer of units learned online, sample by sample: the machinery both rules share.

`huntgather.teach.estimators` makes the paper's two rules of it, as scikit-learn estimators.
This is what they have in common: where the weights start (zero, random or a network's, with a
mask of absent connections), the update over the samples in the order shown, averaging, the
learning-rate schedules, prediction, and the conversion to and from a `Network`.
"""

from __future__ import annotations

from typing import Any, ClassVar, Self

import numpy as np
from numpy.typing import ArrayLike, NDArray
from sklearn.base import BaseEstimator
from sklearn.utils.validation import check_is_fitted, validate_data

from huntgather.sim.network import Network, heaviside
from huntgather.teach.checks import check_learner_params

__all__ = ["ErrorTrace", "OnlineLayer"]

F64 = NDArray[np.float64]


class ErrorTrace:
    """The errors ζ - V of every update so far, in a buffer that grows by doubling.

    A learner updated one sample at a time would otherwise copy its whole history of errors at
    every update (a lesson's 30,000 steps cost seconds that way); `add` returns the rows so far
    as a view, which later additions never change.
    """

    def __init__(self, n_units: int) -> None:
        self._rows: F64 = np.zeros((64, n_units))
        self._n = 0

    def add(self, errors: F64) -> F64:
        """Append errors (n, units) and return every row so far, (total, units)."""
        need = self._n + len(errors)
        if need > len(self._rows):
            grown = np.zeros((max(need, 2 * len(self._rows)), self._rows.shape[1]))
            grown[: self._n] = self._rows[: self._n]
            self._rows = grown
        self._rows[self._n : need] = errors
        self._n = need
        return self._rows[:need]


def _generator(random_state: Any) -> np.random.Generator | np.random.RandomState:
    """random_state as scikit-learn takes it (None, int, RandomState), or a Generator as is."""
    from sklearn.utils import check_random_state

    if isinstance(random_state, np.random.Generator):
        return random_state
    return check_random_state(random_state)


class OnlineLayer(BaseEstimator):
    """Shared machinery: one layer of units, one output per unit, updated sample by sample.

    Subclasses define ``__init__`` with their parameters (scikit-learn reads them from its
    signature); see `WidrowHoff` and `Perceptron` for what each means.
    """

    threshold: ClassVar[bool] = False
    units: ClassVar[str] = "linear"

    @classmethod
    def from_network(cls, net: Network, **params: Any) -> Self:
        """A learner starting from (and resetting to) the weights, bias and mask of net.

        Raises ValueError if net's unit type is not the one this rule trains.
        """
        if net.units != cls.units:
            raise ValueError(
                f"{cls.__name__} trains {cls.units} units, but network "
                f"{net.name or '(unnamed)'!r} has {net.units} units"
            )
        return cls(init=net, **params)

    def _check_settings(self) -> None:
        """Refuse a bad setting in one line (the parameters as set, and any fitted state)."""
        check_learner_params(vars(self))

    def _initialise(self, n_units: int, n_inputs: int) -> None:
        shape = (n_units, n_inputs)
        if isinstance(self.init, Network):
            coef, intercept = self.init.weights.copy(), self.init.bias.copy()
            if coef.shape != shape:
                raise ValueError(f"init network has weights {coef.shape}, data needs {shape}")
        elif self.init == "random":
            rng = _generator(self.random_state)
            coef = rng.uniform(-self.init_scale, self.init_scale, shape)
            intercept = rng.uniform(-self.init_scale, self.init_scale, n_units)
        else:
            coef, intercept = np.zeros(shape), np.zeros(n_units)
        if self.mask is not None:
            mask = np.asarray(self.mask, dtype=bool)
        elif isinstance(self.init, Network):
            mask = self.init.mask.copy()
        else:
            mask = np.ones(shape, dtype=bool)
        if mask.shape != shape:
            raise ValueError(f"mask must be {shape} (units x inputs), got {mask.shape}")
        self.mask_ = mask
        self._coef = np.where(mask, coef, 0.0)
        self._intercept = intercept.astype(float)
        self.coef_, self.intercept_ = self._coef, self._intercept
        self._average = (np.zeros(shape), np.zeros(n_units))
        self._pocket = (self._coef.copy(), self._intercept.copy())
        self._run, self._best_run = np.zeros(n_units, int), np.zeros(n_units, int)
        self.n_updates_ = 0
        self._trace = ErrorTrace(n_units)
        self.errors_: F64 = self._trace.add(np.zeros((0, n_units)))

    def _targets(self, z: np.ndarray, first: bool, classes: ArrayLike | None) -> F64:
        """The targets ζ as numbers, (n_samples, units) or (n_samples,)."""
        return z

    def _validate(self, X: Any, Y: Any, min_samples: int, classes: ArrayLike | None = None):
        if Y is None:
            raise ValueError(
                f"{type(self).__name__} requires y to be passed, but the target y is None"
            )
        self._check_settings()
        first = not hasattr(self, "coef_")
        if not first and self._plain(X, Y):  # a taught sample: numpy's checks suffice
            return X, Y.astype(float)
        if min_samples == 0 and len(X) == 0:  # no samples: only create the weights
            x, z = np.asarray(X, dtype=float), np.asarray(Y, dtype=float)
            if x.ndim != 2 or z.ndim != 2 or len(z):
                raise ValueError(f"no samples: X must be (0, inputs), Z (0, units), got {x.shape}")
            if first:
                self.n_features_in_ = x.shape[1]
            elif x.shape[1] != self.n_features_in_:
                raise ValueError(f"X has {x.shape[1]} features, expected {self.n_features_in_}")
        else:
            x, z = validate_data(
                self,
                X,
                Y,
                reset=first,
                multi_output=True,
                dtype=np.float64,
                y_numeric=not self.threshold,
            )
        if first:
            self.n_outputs_ = 1 if np.ndim(z) == 1 else z.shape[1]
            self._one_output = np.ndim(z) == 1
        zeta = np.asarray(self._targets(z, first, classes), dtype=float)
        zeta = zeta[:, None] if zeta.ndim == 1 else zeta
        n_units = self.coef_.shape[0] if not first else zeta.shape[1]
        if isinstance(self.init, Network) and first:
            n_units = self.init.weights.shape[0]
        if zeta.shape != (x.shape[0], n_units):
            raise ValueError(
                f"Z must be ({x.shape[0]}, {n_units}) (samples x units), got shape {np.shape(Y)}"
            )
        if first:
            self._initialise(n_units, x.shape[1])
        return x, zeta

    def _plain(self, X: Any, Y: Any) -> bool:
        """Whether X and Y are finite float arrays of the fitted shapes (and 0/1 if threshold).

        They are when teaching hands them over sample by sample: then scikit-learn's validation,
        which costs more than the update itself, has nothing to add.
        """
        return (
            not self._one_output
            and not hasattr(self, "feature_names_in_")
            and isinstance(X, np.ndarray)
            and isinstance(Y, np.ndarray)
            and X.dtype == np.float64
            and Y.dtype == np.float64
            and X.ndim == 2
            and X.shape[1] == self.n_features_in_
            and Y.shape == (X.shape[0], self.coef_.shape[0])
            and bool(np.isfinite(X).all() and np.isfinite(Y).all())
            and (not self.threshold or bool(((Y == 0.0) | (Y == 1.0)).all()))
        )

    def partial_fit(self, X: ArrayLike, Y: ArrayLike, classes: ArrayLike | None = None) -> Self:
        """Apply the online rule to each (x, ζ) pair in order; weights are created on first use.

        Args:
            X: (n_samples, inputs) unit inputs V_j (for a recurrent network, the sensor readings
                followed by the previous unit outputs). Zero samples only create the weights.
            Y: (n_samples, units) targets ζ, or (n_samples,) for one unit.
            classes: Perceptron with a 1-D target only: the two labels, on the first call.
        """
        x, z = self._validate(X, Y, 0, classes)
        self._learn(x, z)
        return self

    def fit(self, X: ArrayLike, Y: ArrayLike) -> Self:
        """Reset to the initial weights, then learn online in one pass over the data."""
        for attr in [a for a in self.__dict__ if a.endswith("_") and not a.startswith("__")]:
            del self.__dict__[attr]
        x, z = self._validate(X, Y, 1)
        self._learn(x, z)
        return self

    def _rate(self, x: F64) -> float:
        """η for the update now: constant, decaying with the update count, or normalised."""
        if self.learning_rate == "invscaling":
            return self.eta / (self.n_updates_ + 1) ** self.power_t
        if self.learning_rate == "normalised":
            return self.eta / (1.0 + float(x @ x))
        return self.eta

    def _step(self, eta: float, err: F64, z: F64) -> F64:
        """The per-unit factor multiplying V_j in Δw_ij (and Δθ_i), given ζ − V and ζ."""
        return eta * err

    def _learn(self, x: F64, z: F64) -> None:
        w, b, mask = self._coef, self._intercept, self.mask_
        start = 1 if self.average is True else int(self.average)
        errors = np.empty_like(z)
        for k in range(x.shape[0]):
            act = w @ x[k] + b
            err = z[k] - (heaviside(act) if self.threshold else act)
            errors[k] = err
            if self.pocket:
                self._keep_in_pocket(err == 0.0)
            step = self._step(self._rate(x[k]), err, z[k])
            w += np.where(mask, step[:, None] * x[k], 0.0)
            b += step
            self.n_updates_ += 1
            if start and self.n_updates_ >= start:
                n = self.n_updates_ - start + 1
                aw, ab = self._average
                aw += (w - aw) / n
                ab += (b - ab) / n
        self.errors_ = self._trace.add(errors)
        if self.pocket:
            self.coef_, self.intercept_ = self._pocket
        elif start and self.n_updates_ >= start:
            self.coef_, self.intercept_ = self._average
        else:
            self.coef_, self.intercept_ = w, b

    def _keep_in_pocket(self, correct: NDArray[np.bool_]) -> None:
        """Count each unit's run of correct predictions; pocket its weights at a longer run."""
        self._run = np.where(correct, self._run + 1, 0)
        better = self._run > self._best_run
        self._best_run = np.where(better, self._run, self._best_run)
        pw, pb = self._pocket
        pw[better], pb[better] = self._coef[better], self._intercept[better]

    def _net_input(self, X: ArrayLike) -> F64:
        """The net input Σ_j w_ij V_j + θ_i, (n_samples, units) (or (n_samples,): one unit)."""
        check_is_fitted(self)
        x = validate_data(self, X, reset=False, dtype=np.float64)
        act = x @ self.coef_.T + self.intercept_
        return act[:, 0] if self._one_output else act

    def to_network(self, template: Network, name: str | None = None) -> Network:
        """A copy of template carrying the learned weights and bias (the average, with average).

        Inputs, motors, mask, recurrence and unit type come from template; the name is
        ``name`` or template's name suffixed with "-trained".
        """
        check_is_fitted(self)
        if template.weights.shape != self.coef_.shape:
            raise ValueError(
                f"template weights are {template.weights.shape}, learned weights {self.coef_.shape}"
            )
        net = template.copy()
        net.weights, net.bias = self.coef_.copy(), self.intercept_.copy()
        net.name = name if name is not None else f"{template.name or 'network'}-trained"
        return net

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.target_tags.multi_output = True
        tags.target_tags.required = True
        return tags
