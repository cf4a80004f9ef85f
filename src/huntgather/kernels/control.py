"""Single-layer network controllers, compiled (SPEC "Neural controllers").

Unit i computes V_i = g(sum_j w_ij x_j + theta_i) over the selected sensor readings and, for a
recurrent network, the units' previous outputs; g is the identity (linear units) or the
Heaviside step (threshold units). The two motor commands are M V. The stepwise runner and the
fused rollout both go through `act`, so their sums are taken in the same order.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from huntgather.kernels.jit import inlined, kernel

F64 = NDArray[np.float64]


class Controllers(NamedTuple):
    """One network per robot, stacked: all share shape and recurrence."""

    weights: F64  # (B, U, I [+ U])
    bias: F64  # (B, U)
    motors: F64  # (B, 2, U)
    threshold: NDArray[np.bool_]  # (B,)
    # (I,) which readings feed the inputs (unsigned: no wraparound). A field may be named like a
    # tuple method, which a type checker takes for overriding it.
    index: NDArray[np.uint64]  # type: ignore[assignment]
    recurrent: bool


@inlined
def act(
    weights: np.ndarray, bias: np.ndarray, motor_matrix: np.ndarray, threshold: bool,
    index: np.ndarray, recurrent: bool, readings: np.ndarray, previous: np.ndarray,
    out: np.ndarray, motors: np.ndarray,
) -> tuple[float, float]:  # fmt: skip
    """One network's unit outputs (U,) into out, and its two motor commands into motors.

    The motor commands are also returned, so that the step need not read them back.

    weights (U, I [+ U]), bias (U,), motor_matrix (2, U): the network's rows; index picks its
    inputs from the readings. previous holds the last outputs; a recurrent network reads and
    updates it (others leave it alone).
    """
    n_units, n_in = bias.shape[0], index.shape[0]
    m0 = m1 = 0.0
    for u in range(n_units):
        a = 0.0
        for i in range(n_in):
            a += weights[u, i] * readings[index[i]]
        if recurrent:
            for v in range(n_units):
                a += weights[u, n_in + v] * previous[v]
        a += bias[u]
        if threshold:
            a = 1.0 if a > 0.0 else 0.0
        out[u] = a
        m0 += motor_matrix[0, u] * a
        m1 += motor_matrix[1, u] * a
    if recurrent:
        for u in range(n_units):
            previous[u] = out[u]
    motors[0], motors[1] = m0, m1
    return m0, m1


@kernel
def act_batch(
    ctl: Controllers, readings: np.ndarray, previous: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """`act` for every robot: readings (B, S), previous (B, U) updated; (outputs, motors)."""
    n = readings.shape[0]
    out = np.empty((n, ctl.bias.shape[1]))
    motors = np.empty((n, 2))
    for b in range(n):
        act(
            ctl.weights[b],
            ctl.bias[b],
            ctl.motors[b],
            ctl.threshold[b],
            ctl.index,
            ctl.recurrent,
            readings[b],
            previous[b],
            out[b],
            motors[b],
        )
    return out, motors
