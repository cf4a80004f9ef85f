"""Teacher commands and the unit targets they stand for (SPEC "Training").

A teacher presses one of a few keys; each key means a target value zeta for every unit. The robot
is driven by the same targets through the network's fixed motor matrix, so what the teacher
shows is exactly what the units should have output.
"""

from __future__ import annotations

import difflib
import functools

import numpy as np
from numpy.typing import NDArray

from huntgather.sim.robot import Robot

COMMANDS = ("forward", "left", "right", "stop", "reverse")
UNKNOWN_COMMAND = "unknown teacher command {name!r}{hint}; known: {known}"

#: One unit per motor (left, right). Turns pivot on the inner wheel; reverse needs linear units.
TWO_UNITS = {
    "forward": [1.0, 1.0],
    "left": [0.0, 1.0],
    "right": [1.0, 0.0],
    "stop": [0.0, 0.0],
    "reverse": [-1.0, -1.0],
}
#: Two units per motor, forward and reverse (paper Fig 7: M = [[1, -1, 0, 0], [0, 0, 1, -1]]).
FOUR_UNITS = {
    "forward": [1.0, 0.0, 1.0, 0.0],
    "left": [0.0, 0.0, 1.0, 0.0],
    "right": [1.0, 0.0, 0.0, 0.0],
    "stop": [0.0, 0.0, 0.0, 0.0],
    "reverse": [0.0, 1.0, 0.0, 1.0],
}


def command_table(robot: Robot, n_units: int) -> dict[str, NDArray[np.float64]]:
    """The command-to-targets table for a robot driving a network of n_units units.

    The robot file's own `commands` win; otherwise the defaults for 2 or 4 units.
    """
    table = robot.config.commands
    if table is None:
        defaults = {2: TWO_UNITS, 4: FOUR_UNITS}
        if n_units not in defaults:
            raise ValueError(
                f"no default teacher commands for {n_units} units; give the robot file a "
                "'commands' table with one target per unit"
            )
        table = defaults[n_units]
    out = {name: np.array(z, dtype=float) for name, z in table.items()}
    widths = {len(z) for z in out.values()}
    if widths != {n_units}:
        raise ValueError(
            f"the robot's commands give {sorted(widths)} unit targets; the network has {n_units}"
        )
    return out


def targets_for(table: dict[str, NDArray[np.float64]], name: str) -> NDArray[np.float64]:
    """The unit targets of one command, with a did-you-mean for a wrong name."""
    if name not in table:
        close = difflib.get_close_matches(name, list(table), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ValueError(UNKNOWN_COMMAND.format(name=name, hint=hint, known=", ".join(table)))
    return table[name]


#: A threshold unit is taught "on" where its motors' graded targets reach this much.
ON = 0.5


def targets_from_wheels(
    motors: NDArray[np.float64], threshold: bool, wheels: NDArray[np.float64]
) -> NDArray[np.float64]:
    """The unit targets zeta that graded wheel targets stand for, through the motor matrix M.

    Linear units learn the graded targets themselves: zeta is the least-norm solution of
    M zeta = wheels (zeta = wheels for one unit per motor). Threshold units output 0 or 1, so a
    unit is taught 1 where what it drives is asked for at least ON: (M^T wheels)_i >= 0.5. For
    the two-units-per-motor robot (paper Fig 7) that is "forward" from half speed ahead and
    "reverse" from half speed back.
    """
    m = np.asarray(motors, dtype=float)
    w = np.minimum(np.maximum(np.asarray(wheels, dtype=float), -1.0), 1.0)  # clipped
    if w.shape != (m.shape[0],):
        raise ValueError(f"wheel targets must be {m.shape[0]} numbers, one per motor")
    if threshold:
        return (m.T @ w >= ON).astype(float)
    if _one_per_motor(m):
        return w
    return np.linalg.pinv(m) @ w


def _one_per_motor(m: NDArray[np.float64]) -> bool:
    """Whether the motor matrix is the identity: one unit drives each motor, alone."""
    return _is_identity(m.shape, m.tobytes())


@functools.cache
def _is_identity(shape: tuple[int, ...], data: bytes) -> bool:
    """`_one_per_motor` of a matrix by its shape and bytes (asked at every taught step)."""
    m = np.frombuffer(data).reshape(shape)
    return shape[0] == shape[1] and np.array_equal(m, np.eye(shape[0]))
