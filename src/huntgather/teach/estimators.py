"""The paper's two online rules (§3.2) as scikit-learn estimators: Widrow-Hoff and Perceptron.

Both update every unit's weights after each sensor-actuator pair, in the order the teacher
showed them, with Δw_ij = η (ζ_i − V_i) V_j and the bias θ_i as the weight of a constant input 1.
``WidrowHoff`` is a regressor (like ``SGDRegressor`` with a constant rate and no penalty), and
``Perceptron`` a classifier (like sklearn's ``Perceptron``, classes 0 and 1 per unit); several
units are several outputs. Both work with ``clone``, ``Pipeline``, ``GridSearchCV`` and
``cross_val_score``. Weights are (units, inputs) whatever the target's shape.

Options that keep what was taught (issue 20): ``average`` (the mean of the weights over the
updates, as ``SGDRegressor(average=...)``; ``coef_`` is then the average), ``pocket`` (Perceptron:
the weights with the longest run of correct predictions) and ``learning_rate`` ("constant",
"invscaling": η / t^power_t, "normalised": η / (1 + |x|²), the 1 being the bias's input).
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray
from sklearn.base import ClassifierMixin, RegressorMixin
from sklearn.utils.multiclass import check_classification_targets

from huntgather.sim.network import Network
from huntgather.teach.checks import PERCEPTRON_RULES
from huntgather.teach.online_layer import OnlineLayer

__all__ = ["Perceptron", "WidrowHoff"]

F64 = NDArray[np.float64]


class WidrowHoff(RegressorMixin, OnlineLayer):
    """Widrow-Hoff (LMS) for linear units: Δw_ij = η (ζ_i − V_i) V_j, V_i = Σ_j w_ij V_j + θ_i.

    Paper settings: small random initial weights, η = 0.01, about 2000 pairs. Each update is
    ``SGDRegressor(loss="squared_error", penalty=None, learning_rate="constant", eta0=η)``'s.

    Args:
        eta: learning rate η, a finite number > 0.
        init: "zero", "random" (uniform in ±init_scale) or a Network to start from.
        init_scale: half-width of the random initial weights.
        random_state: for random init: None, an int or a RandomState (as scikit-learn's
            ``check_random_state``), or a numpy Generator, drawn from as it is.
        mask: bool (units × inputs); absent connections stay exactly 0. Defaults to the
            Network's mask when init is a Network, else all connections present.
        average: False; True (average the weights after every update); or n (average from
            the n-th update on), as ``SGDRegressor``. ``coef_`` is then the average.
        learning_rate: "constant" (η), "invscaling" (η / t^power_t at the t-th update) or
            "normalised" (η / (1 + |x|²), normalised LMS).
        power_t: the exponent of "invscaling".
    """

    pocket: ClassVar[bool] = False  # the pocket is a Perceptron option

    def __init__(
        self,
        eta: float = 0.01,
        init: str | Network = "zero",
        init_scale: float = 0.05,
        random_state: Any = None,
        mask: ArrayLike | None = None,
        average: bool | int = False,
        learning_rate: str = "constant",
        power_t: float = 0.25,
    ) -> None:
        self.eta = eta
        self.init = init
        self.init_scale = init_scale
        self.random_state = random_state
        self.mask = mask
        self.average = average
        self.learning_rate = learning_rate
        self.power_t = power_t

    def predict(self, X: ArrayLike) -> F64:
        """Unit outputs V = Σ_j w_ij V_j + θ_i, (n_samples, units) (or (n_samples,))."""
        return self._net_input(X)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.regressor_tags.poor_score = True  # one online pass at a small η, by design
        return tags


class Perceptron(ClassifierMixin, OnlineLayer):
    """Perceptron learning for threshold units (V = 1 if net input > 0, else 0), 0/1 targets.

    rule="standard": Δw_ij = η (ζ_i − V_i) V_j, which changes weights only when ζ_i ≠ V_i.
    rule="literal": the paper's printed form Δw_ij = η ζ_i V_j when ζ_i ≠ V_i. It agrees with the
    standard rule for ±1 targets, but with 0/1 targets the step is 0 on every false positive and
    +η V_j otherwise, so (for non-negative inputs) it can never lower a weight. An ablation only.
    Paper settings: zero initial weights, η = 0.5, 3000 pairs, one pass.

    A 2-D target holds 0/1 per unit (``classes_`` [0, 1], every unit's); a 1-D target (one
    unit) may hold any two labels, the second of ``classes_`` being the unit's 1.

    Args:
        eta, init, init_scale, random_state, mask, average, learning_rate, power_t: as
            `WidrowHoff`'s (average=True is the averaged perceptron).
        rule: "standard" or "literal".
        pocket: keep, per unit, the weights with the longest run of correct predictions
            (Gallant's pocket algorithm); ``coef_`` is then the pocket's.
    """

    threshold: ClassVar[bool] = True
    units: ClassVar[str] = "threshold"
    RULES: ClassVar[tuple[str, ...]] = PERCEPTRON_RULES

    def __init__(
        self,
        eta: float = 0.5,
        init: str | Network = "zero",
        init_scale: float = 0.05,
        random_state: Any = None,
        mask: ArrayLike | None = None,
        rule: str = "standard",
        average: bool | int = False,
        pocket: bool = False,
        learning_rate: str = "constant",
        power_t: float = 0.25,
    ) -> None:
        self.eta = eta
        self.init = init
        self.init_scale = init_scale
        self.random_state = random_state
        self.mask = mask
        self.rule = rule
        self.average = average
        self.pocket = pocket
        self.learning_rate = learning_rate
        self.power_t = power_t

    def _targets(self, z: np.ndarray, first: bool, classes: ArrayLike | None) -> F64:
        if z.ndim == 2:
            if not np.all((z == 0) | (z == 1)):
                raise ValueError("Z must hold 0/1 targets: threshold units only output 0 or 1")
            if first:
                self.classes_ = np.array([0, 1], dtype=z.dtype)  # every unit's
            return z.astype(float)
        check_classification_targets(z)
        if first:
            labels = np.unique(z if classes is None else np.asarray(classes))
            if np.isin(labels, [0, 1]).all() and labels.dtype.kind in "biuf":
                labels = np.array([0, 1], dtype=labels.dtype)
            if len(labels) != 2:
                raise ValueError(
                    "Only binary classification is supported: a threshold unit tells 2 classes "
                    f"apart, and y holds {len(labels)} class(es)"
                )
            self.classes_ = labels
        known = np.isin(z, self.classes_)
        if not known.all():
            raise ValueError(f"y holds a label not in classes_ {self.classes_.tolist()}")
        return (z == self.classes_[1]).astype(float)

    def _step(self, eta: float, err: F64, z: F64) -> F64:
        if self.rule == "literal":
            return np.where(err != 0.0, eta * z, 0.0)
        return eta * err

    def decision_function(self, X: ArrayLike) -> F64:
        """The net input Σ_j w_ij V_j + θ_i, (n_samples, units) (or (n_samples,): one unit)."""
        return self._net_input(X)

    def predict(self, X: ArrayLike) -> np.ndarray:
        """Unit outputs V (0 or 1; for a 1-D target, the label of each)."""
        v = (self.decision_function(X) > 0).astype(int)
        return self.classes_[v]

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.classifier_tags.multi_class = False  # a threshold unit has two states
        tags.classifier_tags.poor_score = True  # one online pass, by design
        return tags
