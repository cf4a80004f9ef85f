"""Online learning for single-layer controllers (paper §3.2): Widrow-Hoff and Perceptron.

Both rules update every unit's weights after each sensor-actuator pair, in the order the teacher
showed them, with Δw_ij = η (ζ_i − V_i) V_j and the bias θ_i as the weight of a constant input 1.
The learners follow scikit-learn conventions: parameters in ``__init__``, learned state in
trailing-underscore attributes, ``fit`` / ``partial_fit`` / ``predict``.
"""

from __future__ import annotations

import difflib
import math
import numbers
from typing import Any, ClassVar, Self

import numpy as np
from numpy.typing import ArrayLike, NDArray

from huntgather.sim.network import Network, heaviside

F64 = NDArray[np.float64]

#: ``train`` rule names and the learner and unit type each one pairs with.
RULES: dict[str, tuple[str, str]] = {
    "widrow-hoff": ("linear", "standard"),
    "perceptron": ("threshold", "standard"),
    "perceptron-literal": ("threshold", "literal"),
}


class _OnlineLearner:
    """Shared machinery: one layer of units, one output per unit, updated sample by sample.

    Args:
        eta: learning rate η, a finite number > 0.
        init: "zero", "random" (uniform in ±init_scale) or a Network to start from.
        init_scale: half-width of the random initial weights.
        random_state: seed for ``numpy.random.default_rng`` (random init only).
        mask: bool (units × inputs); absent connections stay exactly 0. Defaults to the
            Network's mask when init is a Network, else all connections present.
    """

    threshold: ClassVar[bool] = False
    units: ClassVar[str] = "linear"

    def __init__(
        self,
        eta: float,
        init: str | Network = "zero",
        init_scale: float = 0.05,
        random_state: int | np.random.Generator | None = None,
        mask: ArrayLike | None = None,
    ) -> None:
        self.eta = eta
        self.init = init
        self.init_scale = init_scale
        self.random_state = random_state
        self.mask = mask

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

    def _check_params(self) -> None:
        eta = self.eta
        if (
            isinstance(eta, bool)
            or not isinstance(eta, numbers.Real)
            or not math.isfinite(eta)
            or eta <= 0
        ):
            raise ValueError(f"eta (the learning rate) must be a finite number > 0, got {eta!r}")
        if not (isinstance(self.init, Network) or self.init in ("zero", "random")):
            raise ValueError(f"init must be 'zero', 'random' or a Network, got {self.init!r}")
        if self.init == "random" and not (
            isinstance(self.init_scale, numbers.Real) and 0 <= self.init_scale < math.inf
        ):
            raise ValueError(f"init_scale must be a finite number >= 0, got {self.init_scale!r}")

    def _initialise(self, n_units: int, n_inputs: int) -> None:
        shape = (n_units, n_inputs)
        if isinstance(self.init, Network):
            coef, intercept = self.init.weights.copy(), self.init.bias.copy()
            if coef.shape != shape:
                raise ValueError(f"init network has weights {coef.shape}, data needs {shape}")
        elif self.init == "random":
            rng = np.random.default_rng(self.random_state)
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
        self.coef_ = np.where(mask, coef, 0.0)
        self.intercept_ = intercept.astype(float)
        self.n_updates_ = 0
        self.errors_: F64 = np.zeros((0, n_units))

    def _check_data(self, X: ArrayLike, Z: ArrayLike) -> tuple[F64, F64]:
        x = np.asarray(X, dtype=float)
        z = np.asarray(Z, dtype=float)
        fitted = hasattr(self, "coef_")
        n_in = self.coef_.shape[1] if fitted else None
        n_units = self.coef_.shape[0] if fitted else None
        if isinstance(self.init, Network) and not fitted:
            n_units, n_in = self.init.weights.shape
        if x.ndim != 2 or (n_in is not None and x.shape[1] != n_in):
            raise ValueError(f"X must be (n_samples, {n_in or 'inputs'}), got shape {x.shape}")
        if (
            z.ndim != 2
            or z.shape[0] != x.shape[0]
            or (n_units is not None and z.shape[1] != n_units)
        ):
            raise ValueError(
                f"Z must be ({x.shape[0]}, {n_units or 'units'}) (samples x units), "
                f"got shape {z.shape}"
            )
        for name, a in (("X", x), ("Z", z)):
            if not np.all(np.isfinite(a)):
                raise ValueError(f"{name} contains NaN or infinite values")
        if self.threshold and not np.all((z == 0.0) | (z == 1.0)):
            raise ValueError("Z must hold 0/1 targets: threshold units only output 0 or 1")
        return x, z

    def _step(self, err: F64, z: F64) -> F64:
        """The per-unit factor multiplying V_j in Δw_ij (and Δθ_i), given ζ − V and ζ."""
        return self.eta * err

    def partial_fit(self, X: ArrayLike, Z: ArrayLike) -> Self:
        """Apply the online rule to each (x, ζ) pair in order; weights are created on first use.

        Args:
            X: (n_samples, inputs) unit inputs V_j (for a recurrent network, the sensor readings
                followed by the previous unit outputs).
            Z: (n_samples, units) targets ζ.
        """
        self._check_params()
        x, z = self._check_data(X, Z)
        if not hasattr(self, "coef_"):
            self._initialise(z.shape[1], x.shape[1])
        errors = np.empty_like(z)
        for k in range(x.shape[0]):
            act = self.coef_ @ x[k] + self.intercept_
            err = z[k] - (heaviside(act) if self.threshold else act)
            errors[k] = err
            step = self._step(err, z[k])
            self.coef_ += np.where(self.mask_, step[:, None] * x[k], 0.0)
            self.intercept_ += step
        self.n_updates_ += x.shape[0]
        self.errors_ = np.concatenate([self.errors_, errors])
        return self

    def fit(self, X: ArrayLike, Z: ArrayLike) -> Self:
        """Reset to the initial weights, then ``partial_fit`` one pass over the data."""
        for attr in ("coef_", "intercept_", "mask_", "n_updates_", "errors_"):
            self.__dict__.pop(attr, None)
        return self.partial_fit(X, Z)

    def decision_function(self, X: ArrayLike) -> F64:
        """The net input Σ_j w_ij V_j + θ_i, (n_samples, units)."""
        if not hasattr(self, "coef_"):
            raise ValueError(f"this {type(self).__name__} is not fitted yet")
        x = np.asarray(X, dtype=float)
        if x.ndim != 2 or x.shape[1] != self.coef_.shape[1]:
            raise ValueError(f"X must be (n_samples, {self.coef_.shape[1]}), got shape {x.shape}")
        return x @ self.coef_.T + self.intercept_

    def predict(self, X: ArrayLike) -> F64:
        """Unit outputs V, (n_samples, units)."""
        act = self.decision_function(X)
        return heaviside(act) if self.threshold else act

    def to_network(self, template: Network, name: str | None = None) -> Network:
        """A copy of template carrying the learned weights and bias.

        Inputs, motors, mask, recurrence and unit type come from template; the name is
        ``name`` or template's name suffixed with "-trained".
        """
        if not hasattr(self, "coef_"):
            raise ValueError(f"this {type(self).__name__} is not fitted yet")
        if template.weights.shape != self.coef_.shape:
            raise ValueError(
                f"template weights are {template.weights.shape}, learned weights {self.coef_.shape}"
            )
        net = template.copy()
        net.weights, net.bias = self.coef_.copy(), self.intercept_.copy()
        net.name = name if name is not None else f"{template.name or 'network'}-trained"
        return net


class WidrowHoff(_OnlineLearner):
    """Widrow-Hoff (LMS) for linear units: Δw_ij = η (ζ_i − V_i) V_j, V_i = Σ_j w_ij V_j + θ_i.

    Paper settings: small random initial weights, η = 0.01, about 2000 pairs.
    """

    def __init__(
        self,
        eta: float = 0.01,
        init: str | Network = "zero",
        init_scale: float = 0.05,
        random_state: int | np.random.Generator | None = None,
        mask: ArrayLike | None = None,
    ) -> None:
        super().__init__(eta, init, init_scale, random_state, mask)


class Perceptron(_OnlineLearner):
    """Perceptron learning for threshold units (V = 1 if net input > 0, else 0), 0/1 targets.

    rule="standard": Δw_ij = η (ζ_i − V_i) V_j, which changes weights only when ζ_i ≠ V_i.
    rule="literal": the paper's printed form Δw_ij = η ζ_i V_j when ζ_i ≠ V_i. It agrees with the
    standard rule for ±1 targets, but with 0/1 targets the step is 0 on every false positive and
    +η V_j otherwise, so (for non-negative inputs) it can never lower a weight. An ablation only.
    Paper settings: zero initial weights, η = 0.5, 3000 pairs, one pass.
    """

    threshold: ClassVar[bool] = True
    units: ClassVar[str] = "threshold"
    RULES: ClassVar[tuple[str, ...]] = ("standard", "literal")

    def __init__(
        self,
        eta: float = 0.5,
        init: str | Network = "zero",
        init_scale: float = 0.05,
        random_state: int | np.random.Generator | None = None,
        mask: ArrayLike | None = None,
        rule: str = "standard",
    ) -> None:
        super().__init__(eta, init, init_scale, random_state, mask)
        self.rule = rule

    def _check_params(self) -> None:
        super()._check_params()
        if self.rule not in self.RULES:
            raise ValueError(f"unknown rule {self.rule!r}; known rules: {', '.join(self.RULES)}")

    def _step(self, err: F64, z: F64) -> F64:
        if self.rule == "literal":
            return np.where(err != 0.0, self.eta * z, 0.0)
        return self.eta * err


def train(
    network: Network, inputs: ArrayLike, targets: ArrayLike, rule: str, eta: float
) -> Network:
    """Train a copy of network online, one (input, target) pair at a time, in order.

    The paper pairs each rule with one unit type, so a mismatch is an error: "widrow-hoff"
    trains linear units; "perceptron" (and the ablation "perceptron-literal") threshold units.
    Training starts from network's weights and bias and respects its connectivity mask.

    Args:
        network: the controller to start from; it is left unchanged.
        inputs: (n_samples, weights columns) unit inputs; for a recurrent network append the
            previous unit outputs after the sensor readings.
        targets: (n_samples, units) targets ζ (0/1 for threshold units).
        rule: "widrow-hoff", "perceptron" or "perceptron-literal".
        eta: learning rate, a finite number > 0.

    Returns:
        A new Network with the trained weights and bias (same name).
    """
    if rule not in RULES:
        close = difflib.get_close_matches(str(rule), RULES, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ValueError(f"unknown rule {rule!r}{hint}; known rules: {', '.join(RULES)}")
    units, variant = RULES[rule]
    if network.units != units:
        raise ValueError(
            f"rule {rule!r} trains {units} units, but network "
            f"{network.name or '(unnamed)'!r} has {network.units} units"
        )
    learner: _OnlineLearner
    if units == "linear":
        learner = WidrowHoff.from_network(network, eta=eta)
    else:
        learner = Perceptron.from_network(network, eta=eta, rule=variant)
    learner.partial_fit(inputs, targets)
    return learner.to_network(network, name=network.name)
