"""Each hand-wired preset shows the behaviour the paper describes, measured in the simulator."""

import numpy as np
import pytest

import huntgather as hg
from huntgather.experiments.analysis import wheel_speeds

ROBOT = hg.load_robot()


def stimulus_world(tx: float, ty: float, heading_deg: float = 0.0) -> hg.World:
    """An open field (no walls) with one target, the robot at (1, 2)."""
    return hg.load_world(
        {
            "arena": {"width": 6.0, "height": 4.0},
            "walls": False,
            "targets": [{"x": tx, "y": ty}],
            "start": {"x": 1.0, "y": 2.0, "heading_deg": heading_deg},
        }
    )


def bearing_and_distance(ep: hg.Episode, k: int) -> tuple[float, float]:
    """Bearing of the stimulus from the heading (radians, left positive) and its distance."""
    t = ep.world.config.targets[0]
    x, y, th = ep.poses[k]
    b = np.arctan2(t.y - y, t.x - x) - th
    return float((b + np.pi) % (2 * np.pi) - np.pi), float(np.hypot(t.x - x, t.y - y))


def test_love_comes_to_rest_facing_the_stimulus():
    ep = hg.run(stimulus_world(2.6, 2.5), ROBOT, hg.load_controller("love"), 40, 0)
    bearing, dist = bearing_and_distance(ep, -1)
    assert np.max(np.abs(wheel_speeds(ep, ROBOT)[-50:])) < 0.02  # it has come to rest
    assert abs(bearing) < np.radians(20)
    assert dist < 0.18 + 0.04 + 0.15


def test_aggression_turns_towards_the_stimulus_and_speeds_into_it():
    ep = hg.run(stimulus_world(2.6, 2.5), ROBOT, hg.load_controller("aggression"), 20, 0)
    dists = [bearing_and_distance(ep, k)[1] for k in range(len(ep.poses))]
    k_min = int(np.argmin(dists))
    assert dists[k_min] < 0.1  # it hits the stimulus
    speeds = np.mean(wheel_speeds(ep, ROBOT), axis=1)
    assert speeds[:k_min].max() > 1.5 * speeds[0]  # it accelerates as it closes in


def test_fear_turns_away_from_the_stimulus():
    ep = hg.run(stimulus_world(2.6, 2.5), ROBOT, hg.load_controller("fear"), 20, 0)
    b0, _d0 = bearing_and_distance(ep, 0)
    b1, _d1 = bearing_and_distance(ep, -1)
    assert b0 > 0 and abs(b1) > np.radians(45)  # turned until the stimulus left its beams
    assert ep.poses[-1, 2] < -np.radians(8)  # a right turn, away from a stimulus on the left
    assert min(bearing_and_distance(ep, k)[1] for k in range(len(ep.poses))) > 0.5


def test_explorer_slows_near_the_stimulus_then_turns_away_and_speeds_off():
    ep = hg.run(stimulus_world(2.6, 2.1), ROBOT, hg.load_controller("explorer"), 25, 0)
    speeds = np.mean(wheel_speeds(ep, ROBOT), axis=1)
    b1, _ = bearing_and_distance(ep, -1)
    assert speeds.min() < 0.6 * speeds[0]
    assert abs(b1) > np.radians(90)
    assert speeds[-1] > 0.9 * speeds[0]


@pytest.mark.parametrize("preset", ["paper-fig2", "paper-fig4a", "paper-fig4b"])
@pytest.mark.parametrize("heading_deg", [0.0, 90.0])
def test_hunt_and_gather_robots_are_right_handed_at_a_wall_met_head_on(preset, heading_deg):
    world = hg.load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "start": {"x": 2.0, "y": 2.0, "heading_deg": heading_deg},
        }
    )
    ep = hg.run(world, ROBOT, hg.load_controller(preset), 12, 0)
    turn = ep.poses[-1, 2] - ep.poses[0, 2]
    assert turn < -np.radians(45)  # turned clockwise: to the right
    assert ep.metrics["collisions"] == 0


def test_fig4a_drives_past_a_target_beside_its_path_and_fig4b_stops_at_it():
    world = hg.load_world(
        {
            "arena": {"width": 6.0, "height": 4.0},
            "walls": False,
            "targets": [{"x": 2.6, "y": 2.3}],
            "start": {"x": 1.0, "y": 2.0, "heading_deg": 0},
        }
    )
    weak = hg.run(world, ROBOT, hg.load_controller("paper-fig4a"), 15, 0)
    strong = hg.run(world, ROBOT, hg.load_controller("paper-fig4b"), 15, 0)
    assert weak.metrics["gathered"] == 0 and weak.poses[-1, 0] > 4.0  # drove on through
    assert strong.metrics["gathered"] == 1


@pytest.fixture(scope="module")
def random_runs() -> dict[str, list[hg.Episode]]:
    world = hg.load_world("worlds/random.yaml")
    seeds = list(range(500, 540))
    return {
        name: hg.run_batch(
            [world] * len(seeds), ROBOT, hg.load_controller(name), 45, seeds, record=False
        )
        for name in ("paper-fig4a", "paper-fig4b", "recurrent-explorer")
    }


def mean(eps: list[hg.Episode], key: str) -> float:
    return float(np.mean([e.metrics[key] for e in eps]))


def test_fig4b_gathers_more_than_fig4a_on_the_same_worlds(random_runs):
    assert mean(random_runs["paper-fig4b"], "gathered") > 1.5 * mean(
        random_runs["paper-fig4a"], "gathered"
    )


def test_recurrent_explorer_covers_more_of_the_arena_than_fig4b(random_runs):
    assert mean(random_runs["recurrent-explorer"], "coverage") > 1.3 * mean(
        random_runs["paper-fig4b"], "coverage"
    )
    assert mean(random_runs["recurrent-explorer"], "longest_stall") < mean(
        random_runs["paper-fig4b"], "longest_stall"
    )


def test_presets_are_listed_with_descriptions_and_load_by_name():
    names = hg.preset_names()
    assert {
        "fear",
        "aggression",
        "love",
        "explorer",
        "paper-fig2",
        "paper-fig4a",
        "paper-fig4b",
        "recurrent-explorer",
    } <= set(names)
    for name in names:
        net = hg.load_controller(name)
        assert net.name == name and net.description


def test_unknown_preset_suggests_the_closest_name():
    with pytest.raises(hg.ConfigError, match="did you mean 'paper-fig2'"):
        hg.load_controller("paper-fig22")
