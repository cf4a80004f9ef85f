"""The lesson the teaching window gives unless told otherwise (light: no heavy imports).

Recursive least squares from zero weights (the weights that fit everything shown; it has no
learning rate), each target learned with what the person saw a quarter of a second before (a
person's reaction time), and a new round every 30 simulated seconds. The teaching study
(`huntgather reproduce teaching`) measures these with scripted people; docs/window.md says why.
"""

from __future__ import annotations

__all__ = ["ROBOT_RATE_HZ", "WINDOW_LESSON"]

WINDOW_LESSON: dict = {
    "rule": "least-squares",
    "eta": 1.0,
    "init": "zero",
    "delay": 0.25,
    "rounds": 30.0,
}

#: Control ticks a second of a robot driven or taught through the bridge unless told otherwise
#: (`huntgather robot --rate-hz`): what a small board's link and motors keep up with.
ROBOT_RATE_HZ = 8.0
