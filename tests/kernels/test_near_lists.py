"""The lists of nearby objects the fused loop keeps from step to step (nearby.NearLists).

A kept list is made with the cutoff widened by KEEP and the wedge by a turn of TURN, and serves
while its group's apex stays within KEEP / 2 and the heading within TURN; it must be made again
when its objects move or a target goes; the body's clearance from the discs is kept the same
way (bodies.body_overlaps). The stepwise Simulator looks afresh at every step, so the two paths
must give the same episodes bit for bit in worlds where each of those things happens.
"""

from __future__ import annotations

import numpy as np

from huntgather import Network, load_controller, load_robot, load_world, run_batch
from huntgather.kernels.nearby import KEEP, TURN


def _static(**extra):
    """A walled arena of static discs and targets (nothing moves: only the robot's moves and
    the gathered targets make a kept list out of date)."""
    return load_world(
        {
            "arena": {"width": 3.0, "height": 3.0},
            "obstacles": [{"shape": "disc", "x": 1.5, "y": 1.2, "radius": 0.2}],
            "random": {"obstacles": 5, "targets": 4},
            "start": {"x": 0.4, "y": 0.4, "heading_deg": 40},
            **extra,
        }
    )


def _moving(**extra):
    """Discs and targets that move: their lists are out of date at every step."""
    return load_world(
        {
            "arena": {"width": 3.0, "height": 3.0},
            "obstacles": [
                {"shape": "disc", "x": 1.5, "y": 1.5, "radius": 0.2, "velocity": [0.2, -0.1]},
                {"shape": "disc", "x": 0.8, "y": 2.2, "radius": 0.15, "velocity": [0.1, 0.15]},
            ],
            "targets": [{"x": 2.5, "y": 2.5, "velocity": [-0.05, -0.05]}],
            "random": {"obstacles": 3, "targets": 2},
            "start": {"x": 0.4, "y": 0.4, "heading_deg": 40},
            **extra,
        }
    )


def _same(a, b):
    assert a.metrics == b.metrics
    assert a.events == b.events
    assert np.array_equal(a.poses, b.poses)
    assert np.array_equal(a.readings, b.readings)


def _both_paths(worlds, net, seeds):
    robot = load_robot()
    fused = run_batch(worlds, robot, net, 40.0, seeds, record=True, fused=True)
    stepwise = run_batch(worlds, robot, net, 40.0, seeds, record=True, fused=False)
    for f, s in zip(fused, stepwise, strict=True):
        _same(f, s)
    return fused


def test_kept_lists_see_what_fresh_lists_see_as_targets_go():
    seeds = list(range(8))
    fused = _both_paths([_static() for _ in seeds], load_controller("love"), seeds)
    assert sum(e.metrics["gathered"] for e in fused) >= 8  # targets went during the runs


def test_kept_lists_see_what_fresh_lists_see_over_long_drives():
    seeds = list(range(8))
    fused = _both_paths([_static() for _ in seeds], load_controller("explorer"), seeds)
    assert min(e.metrics["distance"] for e in fused) > 50 * KEEP  # lists were made many times


def test_kept_lists_follow_moving_discs_and_targets():
    seeds = [1, 2, 3, 4]
    fused = _both_paths([_moving() for _ in seeds], load_controller("love"), seeds)
    assert sum(e.metrics["gathered"] for e in fused) >= 1


def test_kept_lists_are_made_again_as_the_robot_turns_on_the_spot():
    """Spinning moves the apex little (it is 0.18 m from the axle) but turns the wedges: the
    lists must be made again for the turn alone."""
    spin = Network("linear", ["obstacle_left", "obstacle_right"], [[0, 0], [0, 0]], [-0.3, 0.3])
    seeds = [1, 2, 3, 4]
    worlds = [
        _static(arena={"width": 4.0, "height": 4.0}, random={"obstacles": 12, "targets": 4})
        for _ in seeds
    ]
    fused = _both_paths(worlds, spin, seeds)
    turned = [abs(e.poses[-1, 2] - e.poses[0, 2]) for e in fused]
    assert min(turned) > 20 * TURN


def test_kept_body_clearance_finds_every_collision_with_a_disc():
    """The body is tested against the discs only once it has moved as far as the clearance
    found at the last test (bodies.body_overlaps): a robot curving through obstacles, in an
    arena without walls (every collision is with a disc), static or moving, must collide in
    the same steps as one tested at every step."""
    curve = Network("linear", ["obstacle_left", "obstacle_right"], [[0, 0], [0, 0]], [0.6, 0.55])
    seeds = list(range(6))
    static = [
        _static(
            arena={"width": 4.0, "height": 4.0}, walls=False, random={"obstacles": 10, "targets": 1}
        )
        for _ in seeds
    ]
    moving = [_moving(walls=False) for _ in seeds[:3]]
    fused = _both_paths(static + moving, curve, seeds + seeds[:3])
    assert min(e.metrics["collisions"] for e in fused[: len(seeds)]) >= 2
    assert sum(e.metrics["collisions"] for e in fused[len(seeds) :]) >= 2
