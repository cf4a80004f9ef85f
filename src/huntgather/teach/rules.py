"""The learning rules by name, the paper's settings for each, and the one way to make a learner.

``make_learner(rule, **settings)`` is how every part of the package (``train``, teaching, replay,
the command line) gets a learner: the rule name picks the estimator and unit type, the paper's
defaults (`RULE_DEFAULTS`, §3.2) fill what is not given, and `checks.check_learner_params`
judges every setting once. The estimators themselves are in `huntgather.teach.estimators`
(their shared machinery in `huntgather.teach.online_layer`).
"""

from __future__ import annotations

import difflib
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from huntgather.sim.network import Network
from huntgather.teach.checks import check_eta, check_learner_params
from huntgather.teach.defaults import WINDOW_LESSON
from huntgather.teach.estimators import Perceptron, WidrowHoff
from huntgather.teach.least_squares import RecursiveLeastSquares

__all__ = [
    "RULES",
    "RULE_DEFAULTS",
    "UNIT_RULES",
    "Perceptron",
    "WidrowHoff",
    "check_eta",
    "check_rule",
    "make_learner",
    "rule_for_units",
    "train",
]

#: Rule names and the unit type and Perceptron form each one pairs with.
RULES: dict[str, tuple[str, str]] = {
    "widrow-hoff": ("linear", "standard"),
    "perceptron": ("threshold", "standard"),
    "perceptron-literal": ("threshold", "literal"),
    "least-squares": ("linear", "least-squares"),
}

#: The paper's settings for each rule (§3.2): initial weights and learning rate η.
RULE_DEFAULTS: dict[str, dict[str, Any]] = {
    "widrow-hoff": {"init": "random", "eta": 0.01},
    "perceptron": {"init": "zero", "eta": 0.5},
    "perceptron-literal": {"init": "zero", "eta": 0.5},
    # Recursive least squares has no learning rate; eta stays in the table (and in recordings'
    # headers) only so that every rule has one.
    "least-squares": {"init": "zero", "eta": 1.0},
}


#: The rule a person teaches each unit type with unless they name one: the window's lesson rule
#: (least squares) for linear units; the Perceptron rule, the paper's, for threshold units.
UNIT_RULES: dict[str, str] = {"linear": WINDOW_LESSON["rule"], "threshold": "perceptron"}


def rule_for_units(units: str) -> str:
    """The rule to teach units of this type ("linear" or "threshold") with when none is named.

    Raises:
        ValueError: an unknown unit type.
    """
    if units not in UNIT_RULES:
        raise ValueError(f"unknown unit type {units!r}; known: {', '.join(UNIT_RULES)}")
    return UNIT_RULES[units]


def check_rule(rule: Any) -> str:
    """The rule itself if it is a known rule name, else a ValueError with a did-you-mean."""
    if rule in RULES:
        return rule
    close = difflib.get_close_matches(str(rule), RULES, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    raise ValueError(f"unknown rule {rule!r}{hint}; known rules: {', '.join(RULES)}")


def make_learner(
    rule: str, network: Network | None = None, **settings: Any
) -> WidrowHoff | Perceptron | RecursiveLeastSquares:
    """A learner for the rule, with the paper's defaults for whatever settings are not given.

    Args:
        rule: "widrow-hoff" (linear units), "perceptron" or "perceptron-literal" (threshold).
        network: the network to learn for. Its unit type must be the rule's; its mask is the
            learner's (unless settings give one), and the learner's weights are created now,
            in its shape, so that it can be asked for outputs before the first sample.
        **settings: the estimator's parameters (eta, init, init_scale, random_state, mask,
            average, pocket, learning_rate, power_t). init may also be "network": start from
            network's weights.

    Returns:
        A `WidrowHoff` or `Perceptron`; fitted to no samples yet when network is given.

    Raises:
        ValueError: an unknown rule or setting, a unit-type mismatch, or a bad value.
    """
    units, variant = RULES[check_rule(rule)]
    params = {**RULE_DEFAULTS[rule], **settings}
    if variant == "least-squares":
        return _least_squares(network, params)
    cls = WidrowHoff if units == "linear" else Perceptron
    if units == "threshold":
        params["rule"] = variant
    unknown = sorted(set(params) - set(cls._get_param_names()))
    if unknown:
        close = difflib.get_close_matches(unknown[0], cls._get_param_names(), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ValueError(f"rule {rule!r} has no setting {unknown[0]!r}{hint}")
    if params["init"] == "network":
        if network is None:
            raise ValueError("init 'network' needs a network to start from")
        params["init"] = network
    if network is not None:
        if network.units != units:
            raise ValueError(
                f"rule {rule!r} trains {units} units, but network "
                f"{network.name or '(unnamed)'!r} has {network.units} units"
            )
        params.setdefault("mask", network.mask)
    check_learner_params(params)
    learner = cls(**params)
    if network is not None:
        n_units, n_inputs = network.weights.shape
        learner.partial_fit(np.zeros((0, n_inputs)), np.zeros((0, n_units)))
    return learner


def _least_squares(network: Network | None, params: dict[str, Any]) -> RecursiveLeastSquares:
    """Recursive least squares from the settings it has (the rest of a rule's are unused)."""
    check_eta(params["eta"])
    init = params.get("init", "zero")
    if init == "network":
        if network is None:
            raise ValueError("init 'network' needs a network to start from")
        init = network
    if network is not None and network.units != "linear":
        raise ValueError(
            f"rule 'least-squares' trains linear units, but network "
            f"{network.name or '(unnamed)'!r} has {network.units} units"
        )
    keep = ("forgetting", "delta", "init_scale", "random_state", "mask")
    learner = RecursiveLeastSquares(init=init, **{k: params[k] for k in keep if k in params})
    if learner.mask is None and network is not None:
        learner.mask = network.mask
    if network is not None:
        n_units, n_inputs = network.weights.shape
        learner.partial_fit(np.zeros((0, n_inputs)), np.zeros((0, n_units)))
    return learner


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
    learner = make_learner(rule, network, eta=eta, init="network")
    learner.partial_fit(inputs, targets)
    return learner.to_network(network, name=network.name)
