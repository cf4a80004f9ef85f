"""The Fig 3 failure classifier, on episodes built by hand and on simulated runs."""

import numpy as np

import huntgather as hg
from huntgather.experiments.analysis import (
    classify,
    rest_mask,
    sight_blocked,
    wheel_speeds,
)
from huntgather.sim.simulator import Event

ROBOT = hg.load_robot()


def world(obstacles=(), targets=()) -> hg.World:
    return hg.load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "obstacles": list(obstacles),
            "targets": list(targets),
            "start": {"x": 1.0, "y": 2.0, "heading_deg": 0},
        }
    )


def still_episode(w: hg.World, seconds: float, readings, events=()) -> hg.Episode:
    """An episode of a robot standing still at the start pose, seeing fixed readings."""
    n = round(seconds / hg.DT)
    poses = np.tile(np.array(w.start), (n + 1, 1))
    metrics = {"seconds": seconds, "gathered": 0, "coverage": 0.01}
    return hg.Episode(
        world=w,
        times=np.arange(n + 1) * hg.DT,
        poses=poses,
        readings=np.tile(np.asarray(readings, dtype=float), (n, 1)),
        outputs=np.zeros((n, 2)),
        motors=np.zeros((n, 2)),
        events=list(events),
        metrics=metrics,
    )


def kinds(ep: hg.Episode) -> set[str]:
    return {f.kind for f in classify(ep, ROBOT)}


def test_recovered_wheel_speeds_match_the_commands_of_an_ideal_robot():
    net = hg.Network("linear", ["target_left", "target_right"], np.zeros((2, 2)), [0.8, 0.3])
    ep = hg.run(world(), ROBOT, net, 3, 0)
    speeds = wheel_speeds(ep, ROBOT)
    np.testing.assert_allclose(speeds, 0.3 * ep.motors, atol=1e-9)
    assert not rest_mask(ep, ROBOT).any()


def test_never_sensing_a_target_is_unexplored():
    ep = still_episode(world(targets=[{"x": 3.5, "y": 3.5}]), 3, [0, 0, 0, 0])
    assert kinds(ep) == {"unexplored"}


def test_resting_short_of_a_target_with_an_obstacle_between_is_a_premature_halt():
    w = world(
        obstacles=[{"shape": "disc", "x": 1.6, "y": 2.0, "radius": 0.1}],
        targets=[{"x": 1.9, "y": 2.0}],
    )
    ep = still_episode(w, 3, [0.5, 0.5, 0.3, 0.3])
    found = classify(ep, ROBOT)
    assert [f.kind for f in found] == ["halted-short"]
    assert "line of sight" in found[0].detail
    assert abs(found[0].time - 2.0) < 0.02


def test_resting_within_gathering_distance_is_no_halt():
    w = world(
        obstacles=[{"shape": "disc", "x": 1.0, "y": 2.6, "radius": 0.1}],
        targets=[{"x": 1.3, "y": 2.0}],
    )
    ep = still_episode(w, 3, [0.5, 0.5, 0.9, 0.9])
    assert "halted-short" not in kinds(ep)


def test_a_collision_near_a_sensed_target_is_a_target_collision():
    w = world(
        obstacles=[{"shape": "disc", "x": 1.35, "y": 2.0, "radius": 0.1}],
        targets=[{"x": 1.25, "y": 2.15}],
    )
    hit = Event(1.0, "collision", 1.0, 2.0)
    ep = still_episode(w, 2, [0.9, 0.9, 0.4, 0.0], events=[hit])
    ep.metrics["gathered"] = 1  # rule out the other kinds
    assert kinds(ep) == {"target-collision"}
    far = still_episode(w, 2, [0.9, 0.9, 0.0, 0.0], events=[hit])
    assert "target-collision" not in kinds(far)  # the target was not what drew it in


def test_sight_line_blocking_by_each_obstacle_shape():
    cfg = world(
        obstacles=[
            {"shape": "disc", "x": 2.0, "y": 1.0, "radius": 0.1},
            {"shape": "segment", "from": [2.0, 2.5], "to": [2.0, 3.5]},
            {"shape": "polygon", "points": [[1.9, 0.2], [2.1, 0.2], [2.1, 0.4], [1.9, 0.4]]},
        ]
    ).config
    assert sight_blocked(cfg, (1.0, 1.0), (3.0, 1.0))
    assert sight_blocked(cfg, (1.0, 3.0), (3.0, 3.0))
    assert sight_blocked(cfg, (1.0, 0.3), (3.0, 0.3))
    assert not sight_blocked(cfg, (1.0, 2.0), (3.0, 2.0))


def test_rest_replayed_from_poses_equals_the_engines_clock():
    w = world(targets=[{"x": 1.62, "y": 2.0}])
    net = hg.Network("linear", ["target_left", "target_right"], -1.6 * np.eye(2), [1.0, 1.0])
    ep = hg.run(w, ROBOT, net, 12, 0)
    recorded = rest_mask(ep, ROBOT)
    ep.rest_time = None
    assert recorded.any()
    np.testing.assert_array_equal(rest_mask(ep, ROBOT), recorded)
