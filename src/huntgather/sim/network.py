"""Single-layer neural controllers (paper §3): linear units (Adaline) or threshold units.

Unit i computes V_i = g(sum_j w_ij V_j + theta_i) over the sensor inputs and, for a recurrent
network, the units' own previous outputs. Units drive the motors through a fixed matrix M.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from huntgather.config import ControllerConfig
from huntgather.config.limits import LIMITS, LimitError, check_array

UnitKind = Literal["linear", "threshold"]
UNIT_KINDS = ("linear", "threshold")
N_MOTORS = 2

F64 = NDArray[np.float64]


def heaviside(x: F64) -> F64:
    """The paper's threshold: 1 where x > 0, else 0."""
    return (np.asarray(x) > 0.0).astype(float)


@dataclass(init=False)
class Network:
    """A single layer of units with a connectivity mask and a fixed motor matrix.

    The constructor takes array-likes (nested lists, arrays) and keeps float and bool arrays;
    mask defaults to every connection, motors to one unit per motor.

    Attributes:
        units: "linear" or "threshold".
        inputs: sensor names feeding the network, in order.
        weights: (units, inputs [+ units if recurrent]).
        bias: (units,).
        mask: which connections exist, same shape as weights.
        motors: motors x units, fixed (not trained).
        recurrent: whether previous outputs are extra inputs.
        name, description: for listings and reports.
    """

    units: UnitKind
    inputs: list[str]
    weights: F64
    bias: F64
    mask: NDArray[np.bool_]
    motors: F64
    recurrent: bool = False
    name: str | None = None
    description: str | None = None

    def __init__(
        self,
        units: str,
        inputs: list[str],
        weights: ArrayLike,
        bias: ArrayLike,
        mask: ArrayLike | None = None,
        motors: ArrayLike | None = None,
        recurrent: bool = False,
        name: str | None = None,
        description: str | None = None,
    ) -> None:
        if units not in UNIT_KINDS:
            raise LimitError(f"units: expected 'linear' or 'threshold', got {units!r}")
        self.units = cast(UnitKind, units)  # one of UNIT_KINDS, checked above
        self.inputs = inputs
        self.recurrent, self.name, self.description = recurrent, name, description
        self.weights = np.array(weights, dtype=float, ndmin=2)
        self.bias = np.array(bias, dtype=float).reshape(-1)
        n_units = self.weights.shape[0]
        if mask is None:
            mask = np.ones_like(self.weights, dtype=bool)
        self.mask = np.array(mask, dtype=bool)
        if motors is None:
            motors = np.eye(2, n_units)
        self.motors = np.array(motors, dtype=float, ndmin=2)
        expected = len(self.inputs) + (n_units if self.recurrent else 0)
        if self.weights.shape[1] != expected or self.mask.shape != self.weights.shape:
            raise ValueError(
                f"weights must be {n_units} x {expected} (units x inputs), "
                f"got {self.weights.shape} with mask {self.mask.shape}"
            )
        if np.any(self.weights[~self.mask] != 0.0):
            raise ValueError("weights must be 0 where the mask has no connection")
        if self.bias.shape != (n_units,) or self.motors.shape != (N_MOTORS, n_units):
            raise ValueError(
                f"bias needs one value per unit and motors must be {N_MOTORS} x {n_units} "
                f"(wheels x units), got bias {self.bias.shape} and motors {self.motors.shape}"
            )
        if not 1 <= n_units <= LIMITS["units"].high:
            raise LimitError(
                f"weights: expected 1 to {LIMITS['units'].high:g} units, got {n_units}"
            )
        self.check()

    def check(self) -> None:
        """Refuse NaN, infinite or out-of-range weights, bias and motors (config.limits).

        The compiled kernels trust these numbers; a NaN or 1e308 here would overflow there.
        Call it again after changing the arrays in place.

        Raises:
            LimitError: naming the array and the first bad entry.
        """
        for label in ("weights", "bias", "motors"):
            check_array("weight", getattr(self, label), label)

    @property
    def n_units(self) -> int:
        """Number of units."""
        return int(self.weights.shape[0])

    @property
    def threshold(self) -> bool:
        """Whether the units are threshold units."""
        return self.units == "threshold"

    def outputs(self, inputs: F64, previous: F64 | None = None) -> F64:
        """Unit outputs V for sensor inputs (..., n_inputs), and previous outputs if recurrent."""
        x = np.asarray(inputs, dtype=float)
        if x.shape[-1] != len(self.inputs):
            raise ValueError(f"expected {len(self.inputs)} inputs, got {x.shape[-1]}")
        if self.recurrent:
            prev = np.zeros((*x.shape[:-1], self.n_units)) if previous is None else previous
            x = np.concatenate([x, np.asarray(prev, dtype=float)], axis=-1)
        act = x @ self.weights.T + self.bias
        return heaviside(act) if self.threshold else act

    def motor_values(self, outputs: F64) -> F64:
        """Motor commands M V for unit outputs (..., units)."""
        return np.asarray(outputs) @ self.motors.T

    def copy(self) -> Network:
        """A deep copy (training works on copies)."""
        return Network(
            self.units,
            list(self.inputs),
            self.weights.copy(),
            self.bias.copy(),
            self.mask.copy(),
            self.motors.copy(),
            self.recurrent,
            self.name,
            self.description,
        )

    @classmethod
    def from_config(cls, cfg: ControllerConfig) -> Network:
        """Build a network from a validated controller config."""
        return cls(
            units=cfg.units,
            inputs=list(cfg.inputs),
            weights=np.array(cfg.weights, dtype=float),
            bias=np.zeros(len(cfg.weights)) if cfg.bias is None else np.array(cfg.bias),
            mask=None if cfg.mask is None else np.array(cfg.mask, dtype=bool),
            motors=None if cfg.motors is None else np.array(cfg.motors, dtype=float),
            recurrent=cfg.recurrent,
            name=cfg.name,
            description=cfg.description,
        )

    def to_config(self) -> ControllerConfig:
        """The controller file contents for this network."""
        return ControllerConfig(
            name=self.name,
            description=self.description,
            units=self.units,
            inputs=list(self.inputs),
            recurrent=self.recurrent,
            weights=self.weights.tolist(),
            bias=self.bias.tolist(),
            mask=None if bool(self.mask.all()) else self.mask.tolist(),
            motors=self.motors.tolist(),
        )
