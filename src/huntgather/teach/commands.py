"""Teacher commands and the unit targets they stand for (SPEC "Training").

A teacher presses one of a few keys; each key means a target value zeta for every unit. The robot
is driven by the same targets through the network's fixed motor matrix, so what the teacher
shows is exactly what the units should have output.
"""

from __future__ import annotations

import difflib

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
