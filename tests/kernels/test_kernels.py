"""The compiled engine against the numpy oracle, and its two paths (fused and stepwise) alike.

The oracle (tests/reference_engine.py, tests/reference_geometry.py) is the engine as it was
written in numpy before it was compiled. Poses and readings must agree to 1e-9 over 10,000
steps in worlds with every kind of object; the fused kernel and the stepwise Simulator must
give identical episodes (they share the compiled physics, so bit for bit).
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import reference_engine as ref
import reference_geometry as ref_geometry
from huntgather import DT, Network, kernels, load_controller, load_robot, load_world, run_batch
from huntgather.sim.runner import _fused, fusable
from huntgather.sim.scene import Scene
from huntgather.sim.sensors import sensor_distances
from huntgather.sim.simulator import due, schedule

TOL = 1e-9
INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
FIRST_ORDER = {"motor": {"model": "first_order", "tau": 0.4}}


def every_kind(**extra):
    """A walled 4 m arena with static, bouncing and waypoint discs, a segment, polygons and
    static and moving targets, plus random discs, polygons and targets from the seed."""
    return load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "obstacles": [
                {"shape": "disc", "x": 1.0, "y": 3.0, "radius": 0.25},
                {"shape": "segment", "from": [2.5, 0.6], "to": [3.4, 1.4]},
                {"shape": "polygon", "points": [[2.6, 2.6], [3.3, 2.7], [3.0, 3.3]]},
                {"shape": "disc", "x": 2.0, "y": 2.0, "radius": 0.15, "velocity": [0.11, -0.07]},
                {
                    "shape": "disc",
                    "x": 0.8,
                    "y": 0.8,
                    "radius": 0.12,
                    "speed": 0.15,
                    "waypoints": [[1.6, 0.8], [1.6, 1.6]],
                },
            ],
            "targets": [
                {"x": 3.5, "y": 2.0},
                {"x": 0.5, "y": 2.0, "velocity": [0.02, 0.05]},
                {"x": 2.0, "y": 3.6, "speed": 0.05, "waypoints": [[1.5, 3.6]]},
            ],
            "random": {"obstacles": 3, "targets": 2, "polygons": True},
            "start": {"x": 0.5, "y": 0.4, "heading_deg": 30},
            **extra,
        }
    )


def replay_on_oracle(episode, robot, every=10):
    """Drive the oracle with the motor commands an episode recorded; compare what it sees.

    Poses are compared at every step, readings at every `every`-th (the oracle's sensing is
    slow). Returns the oracle Simulator.
    """
    sim = ref.Simulator(
        Scene.from_worlds([episode.world]), robot, [np.random.default_rng(episode.seed)]
    )
    poses, readings, sampled = [sim.pose[0].copy()], [], []
    for k, motors in enumerate(episode.motors):
        if k % every == 0:
            readings.append(sim.sense()[0].copy())
            sampled.append(k)
        sim.step(motors[None])
        poses.append(sim.pose[0].copy())
    np.testing.assert_allclose(np.array(poses), episode.poses, rtol=0, atol=TOL)
    np.testing.assert_allclose(np.array(readings), episode.readings[sampled], rtol=0, atol=TOL)
    return sim


@pytest.mark.parametrize("robot_map", [None, FIRST_ORDER], ids=["ideal", "first_order"])
def test_fused_engine_matches_the_numpy_oracle_over_10000_steps(robot_map):
    robot, net = load_robot(robot_map), load_controller("paper-fig2")
    (episode,) = run_batch([every_kind()], robot, net, 10_000 * DT, [1])
    assert len(episode.poses) == 10_001
    sim = replay_on_oracle(episode, robot)
    events = [(v.time, v.kind, v.index) for v in episode.events]
    assert [(v.time, v.kind, v.index) for v in sim.events[0]] == events
    assert {"gather", "collision"} <= {kind for _, kind, _ in events}  # something happened
    assert sim.gathered[0] == episode.metrics["gathered"]
    assert sim.collisions[0] == episode.metrics["collisions"]
    assert sim.distance[0] == pytest.approx(episode.metrics["distance"], abs=1e-9)


NOISY_REPLACE = {
    "sensors": [
        {"name": n, "kind": k, "direction_deg": d, "output": "presence", "reliability": p}
        for n, k, d, p in [
            ("obstacle_left", "obstacle", 15, 0.89),
            ("obstacle_right", "obstacle", -15, 0.89),
            ("target_left", "target", 15, 0.82),
            ("target_right", "target", -15, 0.82),
        ]
    ]
}


@pytest.mark.parametrize("robot_map", [None, NOISY_REPLACE], ids=["proximity", "noisy-presence"])
def test_stepwise_engine_matches_the_oracle_with_noise_and_replaced_targets(robot_map):
    """Noise and re-placed targets draw from the worlds' generators in the same order."""
    robot, net = load_robot(robot_map), load_controller("paper-fig2")
    worlds = [every_kind(on_gather="replace"), every_kind(gather="touch", on_gather="replace")]
    assert not fusable(worlds, robot)
    got = run_batch(worlds, robot, net, 20.0, [5, 6])
    want = ref.run_batch(worlds, robot, net, 20.0, [5, 6])
    for g, w in zip(got, want, strict=True):
        np.testing.assert_allclose(g.poses, w.poses, rtol=0, atol=TOL)
        np.testing.assert_allclose(g.readings, w.readings, rtol=0, atol=TOL)
        assert [(v.time, v.kind, v.index) for v in g.events] == [
            (v.time, v.kind, v.index) for v in w.events
        ]
        assert g.metrics == pytest.approx(w.metrics, abs=1e-9)


def test_sensor_distances_match_the_oracle_at_random_poses():
    """Raw distances (no range cut-off) in random scenes, every sensor kind and beam width."""
    rng = np.random.default_rng(11)
    sensors = [
        {
            "name": f"s{i}",
            "kind": "obstacle" if i % 3 else "target",
            "direction_deg": float(rng.uniform(-180, 180)),
            "beam_deg": float(rng.choice([1.0, 30.0, 60.0, 120.0, 180.0])),
            "range": float(rng.uniform(0.2, 3.0)),
            "mount": [float(rng.uniform(-0.2, 0.3)), float(rng.uniform(-0.1, 0.1))],
        }
        for i in range(9)
    ]
    robot = load_robot({"sensors": sensors})
    worlds = [every_kind().populate(np.random.default_rng(s)) for s in range(6)]
    scene = Scene.from_worlds(worlds)
    for t in (0.0, 3.7, 41.2):
        pose = np.column_stack(
            [rng.uniform(-0.2, 4.2, 6), rng.uniform(-0.2, 4.2, 6), rng.uniform(-9, 9, 6)]
        )
        present = rng.random(scene.targets.on.shape) < 0.7
        got = sensor_distances(scene, robot, pose, t, scene.targets, present)
        want = ref_geometry.sensor_distances(scene, robot, pose, t, scene.targets, present)
        assert np.array_equal(np.isinf(got), np.isinf(want))
        np.testing.assert_allclose(got[np.isfinite(got)], want[np.isfinite(want)], atol=TOL)


# ====================================================================== fused equals stepwise
def threshold_net():
    return Network(
        "threshold",
        list(INPUTS),
        [[0.0, -1.5, -0.4, 0.9], [-2.0, 0.0, 0.9, -0.4]],
        [0.5, 0.6],
    )


@pytest.mark.parametrize("robot_map", [None, FIRST_ORDER], ids=["ideal", "first_order"])
@pytest.mark.parametrize("preset", ["paper-fig2", "paper-fig4b", "recurrent-explorer", "thr"])
def test_fused_and_stepwise_give_identical_episodes(robot_map, preset):
    robot = load_robot(robot_map)
    net = threshold_net() if preset == "thr" else load_controller(preset)
    worlds = [
        every_kind(),
        every_kind(gather="touch"),
        every_kind(end_on_collision=True),
        load_world({"arena": {"width": 3.0, "height": 5.0}, "random": {"obstacles": 4}}),
    ]
    seeds = [3, 4, 5, 6]
    for record in (False, True):
        fused = run_batch(worlds, robot, net, 30.0, seeds, record=record, fused=True)
        stepwise = run_batch(worlds, robot, net, 30.0, seeds, record=record, fused=False)
        for f, s in zip(fused, stepwise, strict=True):
            assert f.metrics == s.metrics
            assert f.events == s.events
            assert np.array_equal(f.poses, s.poses)
            assert np.array_equal(f.readings, s.readings)
            assert np.array_equal(f.outputs, s.outputs)
            assert np.array_equal(f.rest_time, s.rest_time)


def test_sensor_and_controller_rates_in_the_fused_kernel():
    sensors = [
        {"name": "obstacle_left", "kind": "obstacle", "direction_deg": 15, "rate_hz": 9},
        {"name": "obstacle_right", "kind": "obstacle", "direction_deg": -15},
        {"name": "target_left", "kind": "target", "direction_deg": 15, "rate_hz": 7.5},
        {"name": "target_right", "kind": "target", "direction_deg": -15},
    ]
    robot = load_robot({"sensors": sensors, "controller_rate_hz": 8})
    net = load_controller("paper-fig2")
    fused = run_batch([every_kind()], robot, net, 20.0, [2], fused=True)[0]
    stepwise = run_batch([every_kind()], robot, net, 20.0, [2], fused=False)[0]
    assert np.array_equal(fused.readings, stepwise.readings)
    assert fused.metrics == stepwise.metrics


@pytest.mark.parametrize("rate", [None, 7.5, 8.0, 9.0, 10.0, 33.3])
def test_schedule_is_due_at_every_step(rate):
    table = schedule(5000, rate)
    assert table.tolist() == [due(k, rate) for k in range(5000)]


def test_results_do_not_depend_on_threads_or_batch_company():
    robot, net = load_robot(), load_controller("paper-fig2")
    worlds = [every_kind()] * 6
    seeds = list(range(6))
    before = kernels.threads()
    try:
        kernels.set_threads(1)
        one = run_batch(worlds, robot, net, 15.0, seeds, record=False)
        kernels.set_threads(2)
        two = run_batch(worlds, robot, net, 15.0, seeds, record=False)
    finally:
        kernels.set_threads(before)
    alone = run_batch(worlds[3:4], robot, net, 15.0, seeds[3:4], record=False)
    assert [e.metrics for e in one] == [e.metrics for e in two]
    assert alone[0].metrics == one[3].metrics and alone[0].events == one[3].events


def test_event_log_overflow_reruns_the_robot():
    """A run with more events than the log holds is run again with room for them all."""
    robot = load_robot()
    net = Network("linear", list(INPUTS), np.zeros((2, 4)), [0.6, 0.2])  # circles, bumping
    worlds = [every_kind().populate(np.random.default_rng(s)) for s in (1, 2)]
    full = _fused(worlds, robot, [net, net], 3000, [1, 2], False)
    tight = _fused(worlds, robot, [net, net], 3000, [1, 2], False, cap=1)
    assert any(len(e.events) > 1 for e in full)
    assert [e.events for e in tight] == [e.events for e in full]
    assert [e.metrics for e in tight] == [e.metrics for e in full]


def test_fused_refuses_what_it_cannot_do():
    robot = load_robot(NOISY_REPLACE)
    with pytest.raises(ValueError, match="stepwise"):
        run_batch([every_kind()], robot, load_controller("paper-fig2"), 1.0, [0], fused=True)


def test_compiled_on_disk_tells_a_cache_with_the_loops_from_an_empty_one(tmp_path):
    """True once the loops have run (this process compiled or loaded them, and the cache
    keeps them); False in a fresh process whose kernel cache is empty."""
    world = load_world({"arena": {"width": 3.0, "height": 3.0}, "targets": [{"x": 2.0, "y": 2.0}]})
    robot = load_robot()
    run_batch([world], robot, load_controller("paper-fig2"), 5 * DT, [0], fused=True)
    run_batch([world], robot, load_controller("paper-fig2"), 5 * DT, [0], fused=False)
    assert kernels.compiled_on_disk() is True
    assert kernels.compiled_on_disk(stepwise=True) is True
    assert kernels.compiled_on_disk(fused=False, stepwise=True) is True
    code = "from huntgather.kernels import compiled_on_disk; print(compiled_on_disk())"
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["False"]
