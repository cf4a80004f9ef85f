"""Probes: what a controller does in one set situation, without running an episode.

A target is gathered only if the robot rests beside it, both wheels still for `REST_TIME`. So
the wheels a controller gives with one ball dead ahead and nothing else in sight tell at once
whether it will stop at balls or drive on through them: the teaching study measured this to be
the main reason a taught robot gathers less than the hand-wired one, and the live window's score
uses it to say so while the person teaches.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from huntgather.sim.network import Network
from huntgather.sim.robot import Robot
from huntgather.sim.runner import sense
from huntgather.sim.world import load_world

__all__ = ["BALL_GAP", "DRIVES_ON", "readings_at_a_ball", "wheels_at_a_ball"]

F64 = NDArray[np.float64]

#: How far (m) past the front of the body the ball of `wheels_at_a_ball` lies: well inside the
#: gather reach, where a hunting robot must have come to rest.
BALL_GAP = 0.08
#: A controller whose faster wheel there is above this share of full speed drives on through
#: balls (paper-fig2, which stops at them, gives 0.03; taught robots that roll through, 0.2-0.6).
DRIVES_ON = 0.1


def readings_at_a_ball(robot: Robot, gap: float = BALL_GAP) -> F64:
    """The robot's readings with one ball dead ahead, `gap` past the front of its body.

    In an empty room (so only the target sensors read), in the robot's sensor order.
    """
    front = robot.config.body_offset + robot.config.body_radius
    radius = 0.04
    x0, y0 = 2.0, 2.0
    world = load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "targets": [{"x": x0 + front + gap + radius, "y": y0, "radius": radius}],
        }
    )
    return sense(world, robot, (x0, y0, 0.0))


def wheels_at_a_ball(net: Network, robot: Robot, gap: float = BALL_GAP) -> F64:
    """The wheel commands (each in [-1, 1]) a controller gives with one ball dead ahead.

    A controller whose wheels are far from 0 with a ball `gap` past its front
    (`readings_at_a_ball`) drives on through the ball: this one number explains most of a
    taught robot's gathering shortfall.
    """
    readings = readings_at_a_ball(robot, gap)
    x = readings[[robot.names.index(name) for name in net.inputs]]
    return np.clip(net.motor_values(net.outputs(x)), -1.0, 1.0)
