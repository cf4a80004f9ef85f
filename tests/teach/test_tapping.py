"""The tapping demonstrator: keys that average to the wheel speeds it means, and what it teaches."""

import math

import numpy as np
import pytest
from matplotlib.path import Path as PolygonPath

import huntgather as hg
from huntgather.experiments.taught import evaluate, random_worlds
from huntgather.sim.robot import load_robot
from huntgather.sim.scene import Scene
from huntgather.sim.simulator import Simulator
from huntgather.teach.lesson import teach
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.tapping import (
    INTENT_BIAS,
    INTENT_WEIGHTS,
    TAUGHT_MASK,
    TappingDemonstrator,
    default_intent,
    taught_blank,
)

ROBOT = hg.load_robot()
ROOM = "worlds/paper-arena.yaml"


def open_field(target: tuple[float, float]) -> hg.World:
    return hg.load_world(
        {
            "arena": {"width": 6.0, "height": 4.0},
            "obstacles": [{"shape": "disc", "x": 2.4, "y": 1.2, "radius": 0.2}],
            "targets": [{"x": target[0], "y": target[1]}],
            "start": {"x": 1.5, "y": 2.0, "heading_deg": -10},
        }
    )


def simulator(world: hg.World, seed: int = 0) -> Simulator:
    return Simulator(Scene.from_worlds([world]), ROBOT, [np.random.default_rng(seed)])


def test_each_wheel_runs_for_the_share_of_steps_the_intent_means():
    world = open_field((2.1, 2.2))
    sim = simulator(world)
    x = hg.sense(world, ROBOT, world.start)
    meant = np.clip(np.array(INTENT_WEIGHTS) @ x + np.array(INTENT_BIAS), 0, 1)
    assert x[2] > 0 and x[0] + x[1] > 0  # a target and an obstacle in view
    assert meant.min() > 0.1 and meant.max() < 0.9
    teacher = TappingDemonstrator(ROBOT)
    teacher.reset(np.random.default_rng(1))
    n = 20_000
    keys = np.array([teacher.command(sim) for _ in range(n)])
    left_runs = np.isin(keys, ["forward", "right"]).mean()
    right_runs = np.isin(keys, ["forward", "left"]).mean()
    sigma = np.sqrt(meant * (1 - meant) / n)
    assert abs(left_runs - meant[0]) < 5 * sigma[0]
    assert abs(right_runs - meant[1]) < 5 * sigma[1]
    # One draw for both wheels: the slower wheel never runs while the faster one stands.
    slower = "left" if meant[0] < meant[1] else "right"
    assert not np.any(keys == ("right" if slower == "left" else "left"))


def test_a_held_up_demonstrator_turns_away_after_a_while():
    intent = default_intent()
    intent.bias = np.array([-1.0, -1.0])  # means to stand still whatever it sees
    teacher = TappingDemonstrator(ROBOT, intent=intent, unstick=0.5, away=0.3)
    teacher.reset(np.random.default_rng(0))
    sim = simulator(open_field((5.0, 3.5)))
    keys = [teacher.command(sim) for _ in range(200)]
    first = keys.index("right")
    assert 49 <= first <= 52 and set(keys[:first]) == {"stop"}
    turn = keys[first:].index("stop")
    assert 29 <= turn <= 31
    assert keys.count("right") in range(2 * turn - 1, 2 * turn + 2)  # and again, later


def test_an_intent_the_demonstrator_cannot_follow_is_refused():
    with pytest.raises(ValueError, match="two linear"):
        TappingDemonstrator(ROBOT, intent=hg.load_controller("paper-fig4a"))
    three = load_robot(
        {"sensors": [{"name": n, "kind": "obstacle", "direction_deg": 0} for n in "abc"]}
    )
    with pytest.raises(ValueError, match="the robot's sensors are a, b, c"):
        TappingDemonstrator(three)


def test_a_robot_put_down_senses_as_one_that_started_there():
    world = hg.load_world(ROOM)
    sim = simulator(world)
    for _ in range(30):
        sim.step(np.array([[1.0, 0.4]]))
    pose = (2.6, 2.6, math.radians(200))
    sim.put_down(0, pose)
    fresh = hg.load_world(
        {
            **world.config.model_dump(by_alias=True),
            "start": {"x": 2.6, "y": 2.6, "heading_deg": 200.0},
        }
    )
    np.testing.assert_allclose(sim.sense()[0], hg.sense(fresh, ROBOT, fresh.start), atol=1e-12)
    assert sim.rest_time[0] == 0 and np.all(sim.wheels[0] == 0)
    np.testing.assert_allclose(sim.pose[0], pose)


def _clear_of_the_furniture(world: hg.World, x: float, y: float, r: float) -> bool:
    cfg = world.config
    if not (r <= x <= cfg.arena.width - r and r <= y <= cfg.arena.height - r):
        return False
    for ob in cfg.obstacles:
        if ob.shape == "disc" and math.dist((x, y), (ob.x, ob.y)) < ob.radius + r:
            return False
        if ob.shape == "polygon":
            poly = PolygonPath(ob.points)
            if poly.contains_point((x, y)) or poly.contains_point((x, y), radius=2 * r):
                return False
        if ob.shape == "segment":
            (ax, ay), (bx, by) = ob.start, ob.end
            t = np.clip(
                ((x - ax) * (bx - ax) + (y - ay) * (by - ay)) / math.dist(ob.start, ob.end) ** 2,
                0,
                1,
            )
            if math.dist((x, y), (ax + t * (bx - ax), ay + t * (by - ay))) < r:
                return False
    return True


def test_scattered_targets_are_all_back_in_free_places_from_the_seed():
    world = hg.load_world(ROOM)
    placed = []
    for _ in range(2):
        sim = simulator(world, seed=5)
        sim.present[0] = False
        sim.scatter(0)
        assert sim.present[0].all()
        xs, ys = sim.targets.positions(0.0, sim.scene.width, sim.scene.height)
        for x, y, r in zip(xs[0], ys[0], sim.targets.r[0], strict=True):
            assert _clear_of_the_furniture(world, x, y, r)
        placed.append((xs.copy(), ys.copy()))
    np.testing.assert_array_equal(placed[0][0], placed[1][0])
    assert not np.allclose(placed[0][0][0], [3.4, 1.8])


def lesson(samples: int, robot=ROBOT, teacher=None, **options):
    """A Widrow-Hoff lesson by the tapping demonstrator in the furnished room."""
    teacher = teacher or TappingDemonstrator(robot)
    world = hg.load_world(ROOM)
    init = options.pop("init", "zero")
    settings = TeachingSettings(rule="widrow-hoff", eta=0.05, init=init)
    return teach(world, robot, taught_blank(), teacher, settings, samples, **options)


def test_teaching_in_rounds_puts_the_robot_down_afresh_every_round():
    s = lesson(1000, rounds=2.0)
    jumps = np.flatnonzero(np.hypot(*np.diff(s.path[:, :2], axis=0).T) > 0.05) + 1
    assert len(s.path) == 1001
    np.testing.assert_array_equal(jumps, np.arange(201, 1000, 200))  # before steps 201, 401, ...
    with pytest.raises(ValueError, match=r"^rounds: expected a finite number >= 0.01"):
        lesson(10, rounds=0.0)


def test_the_keys_teach_least_squares_what_the_meant_speeds_would():
    """On average the keys are the meant speeds, so fitting either gives the same weights."""
    robot = load_robot({"learning_rate_hz": 5.0})
    s = lesson(3000, robot, TappingDemonstrator(robot, unstick=0.0), rounds=30.0)
    meant = np.clip(s.x @ np.array(INTENT_WEIGHTS).T + np.array(INTENT_BIAS), 0, 1)
    assert np.mean((meant > 0) & (meant < 1)) > 0.1  # the keys are not just the meant speeds
    design = np.c_[s.x, np.ones(len(s.x))]
    for unit in range(2):
        cols = np.r_[np.flatnonzero(np.array(TAUGHT_MASK)[unit]), 4]
        from_keys = np.linalg.lstsq(design[:, cols], s.zeta[:, unit], rcond=None)[0]
        from_speeds = np.linalg.lstsq(design[:, cols], meant[:, unit], rcond=None)[0]
        np.testing.assert_allclose(from_keys, from_speeds, atol=0.1)


def test_a_network_taught_by_tapping_drives_as_well_as_the_hand_wired_one():
    """About 3000 pairs, one Widrow-Hoff pass, then 40 unseen random worlds against paper-fig2."""
    s = lesson(3000, load_robot({"learning_rate_hz": 5.0}), seed=1, init="random", rounds=30.0)
    assert np.all(s.network.weights[~np.array(TAUGHT_MASK)] == 0)
    taught, fig2 = evaluate(
        [s.network, hg.load_controller("paper-fig2")],
        random_worlds(6, 3),
        ROBOT,
        60.0,
        range(9100, 9140),
    )
    assert taught["gathered_per_minute"] >= fig2["gathered_per_minute"]
    assert taught["collisions_per_minute"] <= fig2["collisions_per_minute"]


def test_a_lesson_in_rounds_is_recorded_and_replays_to_its_weights_exactly(tmp_path):
    from huntgather.teach.recording import load_recording
    from huntgather.teach.replay import replay

    path = tmp_path / "lesson.jsonl"
    s = lesson(600, rounds=2.0, record=path)
    rec = load_recording(path)
    assert rec.complete and rec.header["notes"]["rounds"] == 2.0
    assert rec.header["mask"] == [list(row) for row in TAUGHT_MASK]
    again = replay(rec)
    np.testing.assert_array_equal(again.weights, s.weights)
    np.testing.assert_array_equal(again.bias, s.bias)
