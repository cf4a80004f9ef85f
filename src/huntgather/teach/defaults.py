"""The lesson the teaching window gives unless told otherwise (light: no heavy imports).

Recursive least squares from zero weights (the weights that fit everything shown; it has no
learning rate), each target learned with what the person saw a quarter of a second before (a
person's reaction time), each sample counting 1 + 30 x its highest obstacle reading (what the
person does beside an obstacle decides whether the robot bumps), and a new round every 30
simulated seconds. The teaching study
(`huntgather reproduce teaching`) measures these with scripted people; docs/window.md says why.
"""

from __future__ import annotations

__all__ = ["ROBOT_RATE_HZ", "WINDOW_LESSON", "obstacle_weight_for"]

WINDOW_LESSON: dict = {
    "rule": "least-squares",
    "eta": 1.0,
    "init": "zero",
    "delay": 0.25,
    "obstacle_weight": 30.0,
    "rounds": 30.0,
}

#: Control ticks a second of a robot driven or taught through the bridge unless told otherwise
#: (`huntgather robot --rate-hz`): what a small board's link and motors keep up with.
ROBOT_RATE_HZ = 8.0


def obstacle_weight_for(rule: str) -> float:
    """The lesson's obstacle weight for a rule unless told: WINDOW_LESSON's for least squares.

    The other rules have none (0): the weighting is a least-squares fit's.
    """
    return float(WINDOW_LESSON["obstacle_weight"]) if rule == "least-squares" else 0.0
