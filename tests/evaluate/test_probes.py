"""The probes: a controller's wheels with one ball dead ahead, against the paper's behaviours."""

import numpy as np
import pytest

from huntgather.evaluate.probes import BALL_GAP, DRIVES_ON, readings_at_a_ball, wheels_at_a_ball
from huntgather.sim.network import Network
from huntgather.sim.presets import INPUTS, load_controller
from huntgather.sim.robot import load_robot
from huntgather.sim.simulator import REST_SPEED


def test_wheels_at_a_ball_tell_a_robot_that_rests_from_one_that_drives_through():
    """Paper §3.1: Fig 2a's linear network comes to rest at a target; Fig 4a's weights on
    threshold units 'turn towards targets but drive on through'; Fig 4b's stop."""
    robot = load_robot()
    fig2 = wheels_at_a_ball(load_controller("paper-fig2"), robot)
    assert np.all(np.abs(fig2) < REST_SPEED / robot.config.max_wheel_speed * 4)
    np.testing.assert_array_equal(wheels_at_a_ball(load_controller("paper-fig4a"), robot), [1, 1])
    np.testing.assert_array_equal(wheels_at_a_ball(load_controller("paper-fig4b"), robot), [0, 0])
    # the readings: only the two target sensors, equal, and as the sensor model says
    readings = readings_at_a_ball(robot)
    names = robot.names
    assert readings[names.index("obstacle_left")] == readings[names.index("obstacle_right")] == 0
    # the target sensors sit at the front of the body with a 1 m range: 1 - gap / range
    assert readings[names.index("target_left")] == readings[names.index("target_right")]
    assert readings[names.index("target_left")] == pytest.approx(1.0 - BALL_GAP / 1.0)


def test_a_network_that_ignores_the_balls_drives_on_and_one_slowing_for_them_stops():
    """The threshold that says a robot drives on through balls: paper-fig2 is below it, and a
    network whose wheels do not slow for a ball is at full speed there."""
    robot = load_robot()
    assert np.abs(wheels_at_a_ball(load_controller("paper-fig2"), robot)).max() < DRIVES_ON
    blind = Network("linear", INPUTS, np.zeros((2, 4)), [1.0, 1.0])
    np.testing.assert_array_equal(wheels_at_a_ball(blind, robot), [1.0, 1.0])
    # slowing by only half of what the two target readings say: still at about half speed there
    half = Network("linear", INPUTS, np.array([[0, 0, -0.25, -0.25], [0, 0, -0.25, -0.25]]), [1, 1])
    t = 1.0 - BALL_GAP
    np.testing.assert_allclose(wheels_at_a_ball(half, robot), [1 - 0.5 * t] * 2)
    assert np.abs(wheels_at_a_ball(half, robot)).max() > DRIVES_ON
