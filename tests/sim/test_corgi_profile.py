"""The CORGI profile (robots/corgi.yaml) and the Fig 7 network (SPEC, paper §4)."""

from pathlib import Path

import numpy as np
import pytest

import huntgather as hg
from huntgather.sim.scene import Scene
from huntgather.sim.simulator import Simulator
from huntgather.teach.commands import FOUR_UNITS, command_table

ROOT = Path(__file__).resolve().parents[2]
CORGI = ROOT / "robots" / "corgi.yaml"


@pytest.fixture(scope="module")
def corgi():
    return hg.load_robot(CORGI)


def test_profile_has_the_spec_values(corgi):
    c = corgi.config
    assert c.motor.model == "first_order" and c.motor.tau == 0.4
    assert c.body_offset == 0.0  # wheels either side of the body centre
    assert (c.controller_rate_hz, c.learning_rate_hz) == (8, 8)
    assert corgi.names == ["obstacle_left", "obstacle_right", "ball_left", "ball_right"]
    rel = {s.name: s.reliability for s in c.sensors}
    assert rel == {
        "obstacle_left": 0.89,
        "obstacle_right": 0.89,
        "ball_left": 0.82,
        "ball_right": 0.82,
    }
    for s in c.sensors:
        assert s.output == "presence" and s.rate_hz == 9
        assert s.mount == (c.body_radius, 0.0)


def test_a_centred_object_registers_on_both_outputs_and_an_offset_one_on_one(corgi):
    world = hg.load_world(
        {
            "arena": {"width": 4, "height": 4},
            "walls": False,
            "targets": [{"x": 2.6, "y": 2.0, "radius": 0.033}],
        }
    )
    centred = hg.sense(world, corgi, (2.0, 2.0, 0.0))
    assert list(centred[2:]) == [1.0, 1.0]
    left = hg.sense(world, corgi, (2.0, 2.0, np.radians(-25)))  # ball 25° to the left
    assert list(left[2:]) == [1.0, 0.0]


@pytest.mark.parametrize("name", ["corgi-fig7", "corgi-handwired"])
def test_fig7_motor_matrix_maps_four_unit_commands_to_wheel_directions(name):
    net = hg.load_controller(name)
    np.testing.assert_array_equal(net.motors, [[1, -1, 0, 0], [0, 0, 1, -1]])
    expected = {
        "forward": [1, 1],
        "left": [0, 1],
        "right": [1, 0],
        "stop": [0, 0],
        "reverse": [-1, -1],
    }
    for cmd, wheels in expected.items():
        np.testing.assert_array_equal(net.motors @ np.array(FOUR_UNITS[cmd]), wheels)


def test_corgi_commands_spin_with_the_inner_wheel_reversed_and_reverse_backs_up(corgi):
    net = hg.load_controller("corgi-fig7")
    table = command_table(corgi, net.n_units)
    wheels = {k: (net.motors @ v).tolist() for k, v in table.items()}
    assert wheels == {
        "forward": [1, 1],
        "left": [-1, 1],
        "right": [1, -1],
        "stop": [0, 0],
        "reverse": [-1, -1],
    }
    assert not hg.load_controller("corgi-fig7").weights.any()


def _frames(robot, seed, frames):
    world = hg.load_world({"arena": {"width": 4, "height": 4}, "walls": False})
    sim = Simulator(Scene.from_worlds([world]), robot, [np.random.default_rng(seed)])
    out = []
    for _ in range(frames):
        out.append(sim.sense()[0].copy())
        sim.step(np.zeros((1, 2)))
    return np.array(out)


def test_noise_is_seeded(corgi):
    a, b, c = (_frames(corgi, s, 300) for s in (1, 1, 2))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_presence_flip_rate_matches_the_reliability(corgi):
    # Nothing in view: every 1 is a flip. Perception runs at 9 Hz, so take one reading per frame.
    steps = 20000
    readings = _frames(corgi, 3, steps)
    from huntgather.sim.simulator import due

    per_frame = readings[[k for k in range(steps) if due(k, 9)]]
    n = len(per_frame)
    for col, p in enumerate([0.89, 0.89, 0.82, 0.82]):
        rate = per_frame[:, col].mean()
        se = np.sqrt(p * (1 - p) / n)
        assert abs(rate - (1 - p)) < 3 * se, (col, rate, 1 - p, se)
