"""The random worlds an evaluation draws unless told otherwise: how many obstacles and targets.

`eval`, `sweep`, `evaluate_controller`, `compare_controllers` and the Gymnasium environments
place this many random objects in their 4 m walled arena. The module holds only these numbers,
so the command line can show them in its help without loading the engine.
"""

from __future__ import annotations

#: Random disc obstacles per world.
RANDOM_OBSTACLES = 6
#: Random targets per world.
RANDOM_TARGETS = 4

__all__ = ["RANDOM_OBSTACLES", "RANDOM_TARGETS"]
