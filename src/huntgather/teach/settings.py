"""One frozen object for how a teaching session learns: the rule, η, the start and the options.

`TeachingSettings.for_rule` fills the paper's settings for a rule from `rules.RULE_DEFAULTS`,
``learner`` makes the learner through `rules.make_learner` (which judges every number, once),
and ``learning`` is what a recording's header keeps of the options, so that `replay` re-learns
a session with averaging or a decaying rate bit for bit.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Literal, Self

import numpy as np
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, Field, model_validator

from huntgather.config.limits import LIMITS
from huntgather.sim.network import Network
from huntgather.sim.simulator import GATHER_DISTANCE
from huntgather.teach.checks import LEARNING_RATES, check_learner_params
from huntgather.teach.estimators import Perceptron, WidrowHoff
from huntgather.teach.least_squares import RecursiveLeastSquares
from huntgather.teach.rules import RULE_DEFAULTS, check_rule, make_learner

#: The longest reaction delay a lesson takes, seconds (the limits table's).
MAX_DELAY = LIMITS["delay"].high
#: The largest obstacle weight a lesson takes (the limits table's).
MAX_OBSTACLE_WEIGHT = LIMITS["obstacle_weight"].high
#: Where the weights start: zero, small random (from the session's seed) or the network's.
Init = Literal["zero", "random", "network"]
#: How near 0 every unit target is where a person stands still (`at_rest`).
STILL = 0.05
#: The options a recording's header keeps (under notes["learning"]) besides rule and eta.
OPTIONS = ("init_scale", "average", "pocket", "learning_rate", "power_t")


class TeachingSettings(BaseModel):
    """How a teaching session learns. Frozen; unknown keys are errors.

    Attributes:
        rule: "widrow-hoff", "perceptron", "perceptron-literal" or "least-squares".
        eta: learning rate η (a finite number > 0).
        init: "zero", "random" or "network" (continue the given network's weights).
        init_scale: half-width of random initial weights.
        average: False, True or n: average the weights from the n-th update (coef_ is then
            the average, and so is the network the session hands on).
        pocket: Perceptron rules only: keep the weights of the longest run of correct outputs.
        learning_rate: "constant", "invscaling" (η / t^power_t) or "normalised" (η/(1+|x|²)).
        power_t: the exponent of "invscaling".
        learn_hz: how often a sample is learned from in the simulator (None: every 10 ms
            step); a finite number > 0.
        delay: the teacher's reaction time, seconds (0 to MAX_DELAY): each target is learned
            with the inputs the teacher saw that long before it.
        obstacle_weight: least squares only: each sample counts 1 + obstacle_weight x the
            highest obstacle reading it was learned with (0: all count the same). What a person
            does beside an obstacle decides whether the robot bumps; in the open almost any
            drive will do, so those samples count less (`obstacle_weights`).
        keep_rests: least squares only: where the person stood still beside a ball (`at_rest`),
            the robot's mean output is exactly theirs (`RecursiveLeastSquares`' kept samples),
            so that it stops where they stopped.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, arbitrary_types_allowed=True)

    rule: str
    eta: float = Field(strict=True)
    init: Init = "network"
    init_scale: float = 0.05
    average: bool | int = False
    pocket: bool = False
    learning_rate: Literal[LEARNING_RATES] = "constant"  # type: ignore[valid-type]
    power_t: float = 0.25
    learn_hz: float | None = Field(default=None, allow_inf_nan=False, gt=0)
    delay: float = Field(default=0.0, allow_inf_nan=False, ge=0.0, le=MAX_DELAY)
    obstacle_weight: float = Field(default=0.0, allow_inf_nan=False, ge=0.0, le=MAX_OBSTACLE_WEIGHT)
    keep_rests: bool = Field(default=False, strict=True)

    @model_validator(mode="after")
    def _check(self) -> Self:
        check_rule(self.rule)
        params = self.learner_params()
        check_learner_params({**params, "init": "zero" if self.init == "network" else self.init})
        online = {"average": False, "pocket": False, "learning_rate": "constant"}
        for key, plain in online.items():
            if self.rule == "least-squares" and getattr(self, key) != plain:
                raise ValueError(
                    f"{key} is an online rule's option; rule 'least-squares' has no learning "
                    "rate and keeps every sample exactly"
                )
        if self.pocket and not self.rule.startswith("perceptron"):
            raise ValueError("pocket is a Perceptron option; rule 'widrow-hoff' has none")
        if self.keep_rests and self.rule != "least-squares":
            raise ValueError(f"keep_rests is a least-squares option; rule {self.rule!r} has none")
        if self.obstacle_weight and self.rule != "least-squares":
            raise ValueError(
                f"obstacle_weight is a least-squares option; rule {self.rule!r} has none"
            )
        return self

    @classmethod
    def for_rule(cls, rule: str, **changes: Any) -> Self:
        """The paper's settings for rule (`RULE_DEFAULTS`: init and η), with changes over them."""
        return cls(**{"rule": check_rule(rule), **RULE_DEFAULTS[rule], **changes})

    def learner_params(self) -> dict[str, Any]:
        """The estimator parameters these settings give (init "network" stays a name)."""
        if self.rule == "least-squares":
            return {"eta": self.eta, "init": self.init, "init_scale": self.init_scale}
        params = self.model_dump(
            exclude={"rule", "learn_hz", "delay", "obstacle_weight", "keep_rests"}
        )
        if not self.rule.startswith("perceptron"):
            params.pop("pocket")
        return params

    @property
    def learning(self) -> dict[str, Any]:
        """What a recording keeps of the options besides rule, η and the initial weights."""
        kept = {key: getattr(self, key) for key in OPTIONS} | {"init": self.init}
        kept |= {"obstacle_weight": self.obstacle_weight} if self.obstacle_weight else {}
        return kept | ({"keep_rests": True} if self.keep_rests else {})

    def learner(
        self, network: Network, rng: np.random.Generator | None = None
    ) -> WidrowHoff | Perceptron | RecursiveLeastSquares:
        """The learner for network: weights created, from rng when init is "random"."""
        return make_learner(self.rule, network, random_state=rng, **self.learner_params())


def obstacle_columns(kinds: Mapping[str, str], inputs: Sequence[str]) -> list[int]:
    """Which of a learner's input columns are obstacle readings.

    Args:
        kinds: each sensor's kind ("obstacle" or "target") by its name.
        inputs: the columns' names (sensors, then a recurrent layer's previous outputs).
    """
    return [i for i, name in enumerate(inputs) if kinds.get(name) == "obstacle"]


def obstacle_weights(
    weight: float, x: NDArray[np.float64], columns: Sequence[int]
) -> NDArray[np.float64] | None:
    """How much each sample of x (samples, inputs) counts: 1 + weight x its top obstacle reading.

    None when every sample counts the same (weight 0, or no obstacle columns).
    """
    if not weight or not len(columns):
        return None
    near: NDArray[np.float64] = x[:, np.asarray(columns, dtype=np.intp)].max(axis=1)
    return 1.0 + weight * near


def target_columns(
    sensors: Mapping[str, tuple[str, float, str]], inputs: Sequence[str]
) -> tuple[list[int], NDArray[np.float64]]:
    """Which input columns are target distances, and each one's reading at the gather distance.

    A target is gathered when the robot rests with the front of its body within
    GATHER_DISTANCE of it; a target sensor, mounted at the front, then reads at least
    1 - GATHER_DISTANCE / its range (0 for a sensor that does not see that far: then anything
    it sees is that near). A sensor that reports presence only (1 when anything is in sight)
    says nothing of the distance, and is left out.

    Args:
        sensors: each sensor's kind ("obstacle" or "target"), range (m) and output
            ("proximity" or "presence"), by its name.
        inputs: the columns' names (sensors, then a recurrent layer's previous outputs).
    """
    distance = {
        name
        for name, (kind, _, output) in sensors.items()
        if (kind, output) == ("target", "proximity")
    }
    columns = [i for i, name in enumerate(inputs) if name in distance]
    near = np.array([max(0.0, 1.0 - GATHER_DISTANCE / sensors[inputs[i]][1]) for i in columns])
    return columns, near


def at_rest(
    x: NDArray[np.float64],
    zeta: NDArray[np.float64],
    columns: Sequence[int],
    near: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """Which samples show the person standing still beside a ball, close enough to gather it.

    Every unit target is within STILL of 0, and a target reading (columns) sees a ball (above
    0) at least as near as the gather distance (near, from `target_columns`).
    """
    if not len(columns):
        return np.zeros(len(x), bool)
    still: NDArray[np.bool_] = np.abs(zeta).max(axis=1) < STILL
    seen = x[:, np.asarray(columns, dtype=np.intp)]
    beside = ((seen >= near) & (seen > 0.0)).any(axis=1)
    return still & beside
