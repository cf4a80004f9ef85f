"""The one check of a learner's settings, so that η and the rest are judged in one place.

One message, whatever the caller: an estimator's fit, ``make_learner``, the settings object,
the batched learner and the command line.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from typing import Any

from huntgather.sim.network import Network

#: The learning-rate schedules: η as given, η / t^power_t at update t, η / (1 + |x|²).
LEARNING_RATES = ("constant", "invscaling", "normalised")
INITS = ("zero", "random")
#: The Perceptron's two forms of the step (see `Perceptron`).
PERCEPTRON_RULES = ("standard", "literal")


def _number(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def check_eta(eta: Any, name: str = "eta") -> float:
    """The learning rate η itself, if it is a finite number in the limits' range.

    The range is `config.limits`' "eta"; anything else raises the one ValueError every caller
    reports.

    Args:
        eta: the learning rate to check.
        name: what the caller calls it in the message (the command line: "--eta").
    """
    from huntgather.config.limits import check

    return float(check("eta", eta, name))


def check_learner_params(params: Mapping[str, Any]) -> None:
    """The one check of a learner's settings (η, init, init_scale, average, pocket, rates).

    Raises:
        ValueError: one line naming the setting, what it must be and what it was.
    """
    from huntgather.config.limits import check

    check_eta(params["eta"])
    init = params.get("init", "zero")
    if not (isinstance(init, Network) or init in INITS):
        raise ValueError(f"init must be 'zero', 'random' or a Network, got {init!r}")
    scale = params.get("init_scale", 0.05)
    if not (_number(scale) and 0 <= scale < math.inf):
        raise ValueError(f"init_scale must be a finite number >= 0, got {scale!r}")
    average = params.get("average", False)
    # numbers.Integral's stubs have no ">", which every integer type has.
    if not (isinstance(average, bool) or (isinstance(average, numbers.Integral) and average > 0)):  # type: ignore[operator]
        raise ValueError(f"average must be False, True or a whole number >= 1, got {average!r}")
    rate = params.get("learning_rate", "constant")
    if rate not in LEARNING_RATES:
        raise ValueError(f"learning_rate must be one of {', '.join(LEARNING_RATES)}, got {rate!r}")
    power = params.get("power_t", 0.25)
    if not (_number(power) and 0 <= power < math.inf):
        raise ValueError(f"power_t must be a finite number >= 0, got {power!r}")
    check("power_t", power, "power_t")  # and within the limits' range
    pocket = params.get("pocket", False)
    if not isinstance(pocket, bool):
        raise ValueError(f"pocket must be True or False, got {pocket!r}")
    if pocket and average:
        raise ValueError("pocket and average are two ways to keep weights: choose one")
    rule = params.get("rule", "standard")
    if rule not in PERCEPTRON_RULES:
        raise ValueError(f"unknown rule {rule!r}; known rules: {', '.join(PERCEPTRON_RULES)}")
