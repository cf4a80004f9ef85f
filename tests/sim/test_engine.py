"""The simulator: determinism, batching, events, metrics, sample-and-hold, moving objects.

Runs are kept to a few simulated seconds. Where exact timings matter the Simulator is driven
directly with motor commands (ideal motors: wheel speed = 0.3 m/s x command, at once).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from huntgather import DT, Network, load_robot, load_world, run, run_batch, sense
from huntgather.sim.scene import Scene
from huntgather.sim.simulator import GATHER_DISTANCE, REST_RADIUS, REST_TIME, Simulator

INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
ARENA = {"width": 4.0, "height": 4.0}


def constant(left, right):
    """A network that ignores its inputs: zero weights, the motor commands as bias."""
    return Network("linear", list(INPUTS), np.zeros((2, 4)), np.array([left, right]))


def hunter():
    """A hunt-and-gather wiring (crossed inhibitory obstacles, uncrossed inhibitory targets),
    defined here so that these tests do not depend on the presets' tuning."""
    return Network(
        "linear", list(INPUTS), [[0.0, -1.5, -1.1, 0.0], [-2.0, 0.0, 0.0, -1.1]], [1.0, 1.0]
    )


def love():
    """Braitenberg 'love' on the target sensors: uncrossed inhibitory, comes to rest facing it."""
    return Network("linear", INPUTS[2:], [[-1.1, 0.0], [0.0, -1.1]], [1.0, 1.0])


def world(**kw):
    return load_world({"arena": ARENA, **kw})


def simulator(w, robot=None, seed=0):
    rng = np.random.default_rng(seed)
    concrete = w.populate(rng)
    return Simulator(Scene.from_worlds([concrete]), robot or load_robot(), [rng])


def drive(sim, left, right, steps):
    for _ in range(steps):
        sim.sense()
        sim.step(np.array([[left, right]]))


START = {"x": 1.0, "y": 2.0, "heading_deg": 0.0}  # the front of the body is at x = 1.18


# ====================================================================== determinism and batches
RANDOM_WORLD = {"random": {"obstacles": 6, "targets": 3, "polygons": True}}
NOISY_ROBOT = {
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


@pytest.mark.parametrize("robot_map", [None, NOISY_ROBOT], ids=["proximity", "noisy-presence"])
def test_same_seed_gives_identical_runs(robot_map):
    w, robot, net = world(**RANDOM_WORLD), load_robot(robot_map), hunter()
    a = run(w, robot, net, 3.0, seed=7)
    b = run(w, robot, net, 3.0, seed=7)
    assert np.array_equal(a.poses, b.poses)
    assert np.array_equal(a.readings, b.readings)
    assert np.array_equal(a.outputs, b.outputs)
    assert a.metrics == b.metrics
    assert a.events == b.events
    assert a.world.config == b.world.config


def test_different_seeds_differ():
    w, robot, net = world(**RANDOM_WORLD), load_robot(), hunter()
    a = run(w, robot, net, 3.0, seed=1)
    b = run(w, robot, net, 3.0, seed=2)
    assert a.world.config.obstacles != b.world.config.obstacles
    assert a.world.config.targets != b.world.config.targets
    assert not np.array_equal(a.readings, b.readings)
    assert not np.array_equal(a.poses, b.poses)


def test_noise_depends_on_the_seed_only():
    """Same fixed world, noisy sensors: the seed alone decides the noise."""
    w = world(obstacles=[{"shape": "disc", "x": 2.0, "y": 2.0, "radius": 0.3}], start=START)
    robot, net = load_robot(NOISY_ROBOT), constant(0.3, 0.3)
    a, b, c = (run(w, robot, net, 1.0, seed=s) for s in (5, 5, 6))
    assert np.array_equal(a.readings, b.readings)
    assert not np.array_equal(a.readings, c.readings)
    # the truth is "obstacle ahead" on both sides; about 89% of frames say so
    assert 0.8 < a.readings[:, :2].mean() < 0.97


def test_batch_equals_single_runs_exactly():
    """World i with seed i in a batch is the single run with seed i, bit for bit."""
    worlds = [
        world(**RANDOM_WORLD),
        load_world(
            {
                "arena": {"width": 3.0, "height": 5.0},
                "obstacles": [{"shape": "segment", "from": [1, 1], "to": [2, 2]}],
                "random": {"obstacles": 2, "targets": 1},
            }
        ),
        world(
            obstacles=[
                {"shape": "disc", "x": 2.0, "y": 1.2, "radius": 0.15, "velocity": [0.06, 0.04]}
            ],
            targets=[{"x": 2.0, "y": 2.0}],
            start=START,
            gather="touch",
        ),  # this one ends early, when its only target is gathered
        world(**RANDOM_WORLD),
    ]
    seeds = [11, 12, 13, 14]
    for robot_map in (None, NOISY_ROBOT):
        robot = load_robot(robot_map)
        fig2 = hunter()
        nets = [fig2, fig2, constant(1.0, 1.0), fig2]
        batch = run_batch(worlds, robot, nets, 4.0, seeds)
        for w, s, net, ep in zip(worlds, seeds, nets, batch, strict=True):
            single = run(w, robot, net, 4.0, seed=s)
            assert np.array_equal(single.poses, ep.poses)  # exact, not merely 1e-12
            assert np.array_equal(single.readings, ep.readings)
            assert single.metrics == ep.metrics
            assert single.events == ep.events
    assert batch[2].metrics["gathered"] == 1 and batch[2].metrics["seconds"] < 4.0


def test_batch_with_several_networks():
    worlds = [world(start=START, walls=False)] * 2
    eps = run_batch(worlds, load_robot(), [constant(0.5, 0.5), constant(1.0, 1.0)], 1.0, [0, 0])
    assert eps[0].metrics["distance"] == pytest.approx(0.15, abs=1e-9)
    assert eps[1].metrics["distance"] == pytest.approx(0.30, abs=1e-9)


def test_recorded_outputs_are_the_networks_outputs():
    w, robot, net = world(**RANDOM_WORLD), load_robot(), hunter()
    ep = run(w, robot, net, 2.0, seed=3)
    np.testing.assert_allclose(ep.outputs, net.outputs(ep.readings), rtol=0, atol=1e-12)
    np.testing.assert_allclose(ep.motors, net.motor_values(ep.outputs), rtol=0, atol=1e-12)
    assert ep.poses.shape == (201, 3) and ep.readings.shape == (200, 4)
    np.testing.assert_allclose(ep.times, np.arange(201) * DT)


# ====================================================================== collisions
WALL_RUN = {"start": {"x": 3.0, "y": 2.0, "heading_deg": 0.0}}
# body centre x = 3.08 + 0.15 t overlaps the wall x = 4 while 3.9 < x < 4.1:
# from t = 0.82 / 0.15 = 5.4667 s to 1.02 / 0.15 = 6.8 s
T_IN, T_OUT = 0.82 / 0.15, 1.02 / 0.15


def test_collision_counted_once_per_contact():
    ep = run(world(**WALL_RUN), load_robot(), constant(0.5, 0.5), 8.0)
    assert ep.metrics["collisions"] == 1
    (hit,) = ep.events_of("collision")
    assert T_IN < hit.time <= T_IN + DT + 1e-9
    assert ep.metrics["contact_time"] == pytest.approx(T_OUT - T_IN, abs=DT + 1e-9)
    assert ep.metrics["seconds"] == pytest.approx(8.0)


def test_contact_time_grows_while_overlapping():
    sim = simulator(world(**WALL_RUN))
    last_contact, grew = 0.0, 0
    for _ in range(800):
        sim.sense()
        sim.step(np.array([[0.5, 0.5]]))
        t = sim.time
        if T_IN + 1e-9 < t < T_OUT - 1e-9:
            assert sim.in_contact[0]
            assert sim.contact_time[0] == pytest.approx(last_contact + DT, abs=1e-12)
            grew += 1
        elif t < T_IN - 1e-9 or t > T_OUT + 1e-9:
            assert not sim.in_contact[0]
            assert sim.contact_time[0] == pytest.approx(last_contact, abs=1e-12)
        last_contact = sim.contact_time[0]
    assert grew > 100
    assert sim.collisions[0] == 1


def test_two_contacts_count_twice():
    sim = simulator(world(**WALL_RUN))
    drive(sim, 1.0, 1.0, 300)  # body centre at 3.98: in contact
    assert sim.in_contact[0] and sim.collisions[0] == 1
    drive(sim, 1.0, 1.0, 10)  # still the same contact
    drive(sim, -1.0, -1.0, 100)  # back out
    assert not sim.in_contact[0] and sim.collisions[0] == 1
    drive(sim, 1.0, 1.0, 100)  # and in again
    assert sim.in_contact[0] and sim.collisions[0] == 2
    assert [e.kind for e in sim.events[0]] == ["collision", "collision"]


@pytest.mark.parametrize(
    "obstacle",
    [
        {"shape": "disc", "x": 2.0, "y": 2.0, "radius": 0.2},
        {"shape": "segment", "from": [2.0, 1.0], "to": [2.0, 3.0]},
        {"shape": "polygon", "points": [[1.9, 1.5], [2.5, 1.5], [2.5, 2.5], [1.9, 2.5]]},
    ],
)
def test_collision_with_each_obstacle_shape(obstacle):
    ep = run(
        world(obstacles=[obstacle], start=START, walls=False), load_robot(), constant(1.0, 1.0), 4.0
    )
    # the body (centre 1.08 + 0.3 t, radius 0.1) first touches the obstacle's near side
    near = {"disc": 1.8, "segment": 2.0, "polygon": 1.9}[obstacle["shape"]]
    t_in = (near - 0.1 - 1.08) / 0.3
    (hit,) = ep.events_of("collision")
    assert t_in < hit.time <= t_in + DT + 1e-9


def test_end_on_collision_ends_at_first_contact():
    ep = run(world(end_on_collision=True, **WALL_RUN), load_robot(), constant(0.5, 0.5), 8.0)
    assert ep.metrics["collisions"] == 1
    kinds = [e.kind for e in ep.events]
    assert kinds == ["collision", "end:collision"]
    t_end = ep.events[-1].time
    assert ep.events[0].time == t_end
    assert T_IN < t_end <= T_IN + DT + 1e-9
    assert ep.metrics["seconds"] == pytest.approx(t_end)
    assert len(ep.poses) == round(t_end / DT) + 1
    assert ep.metrics["contact_time"] == pytest.approx(DT)


# ====================================================================== gathering
def target_world(x, **kw):
    return world(targets=[{"x": x, "y": 2.0, "radius": 0.04}], start=START, walls=False, **kw)


def drive_then_stop(sim, travel, rest_steps):
    """Forward at 0.3 m/s for travel metres, then zero commands for rest_steps steps."""
    drive(sim, 1.0, 1.0, round(travel / 0.003))
    drive(sim, 0.0, 0.0, rest_steps)


def test_rest_gathers_after_half_a_second():
    # stop with the front at x = 1.90: the target's edge is 0.06 m away
    sim = simulator(target_world(2.0))
    drive(sim, 1.0, 1.0, 240)
    assert sim.gathered[0] == 0
    drive(sim, 0.0, 0.0, round(REST_TIME / DT) - 1)
    assert sim.gathered[0] == 0  # 0.49 s at rest
    drive(sim, 0.0, 0.0, 1)
    assert sim.gathered[0] == 1  # 0.5 s at rest
    gather = [e for e in sim.events[0] if e.kind == "gather"]
    assert len(gather) == 1 and gather[0].time == pytest.approx(2.9)
    assert sim.first_gather[0] == pytest.approx(2.9)
    assert not sim.present[0, 0]
    assert sim.done[0]  # the only target: the episode is over
    assert sim.events[0][-1].kind == "end:all-gathered"


@pytest.mark.parametrize(("gap", "gathered"), [(0.14, 1), (0.16, 0), (0.3, 0)])
def test_rest_gathers_only_within_gather_distance(gap, gathered):
    # front stops at x = 1.90; the target's edge is gap beyond it
    sim = simulator(target_world(1.90 + gap + 0.04))
    drive_then_stop(sim, 0.72, 200)
    assert sim.gathered[0] == gathered
    assert GATHER_DISTANCE == 0.15


def test_rest_must_last():
    """Two rests of 0.4 s near the target, with a short move between: nothing gathered."""
    sim = simulator(target_world(2.05))
    drive(sim, 1.0, 1.0, 230)
    drive(sim, 0.0, 0.0, 40)
    drive(sim, 1.0, 1.0, 5)
    drive(sim, 0.0, 0.0, 40)
    assert sim.gathered[0] == 0
    drive(sim, 0.0, 0.0, 10)
    assert sim.gathered[0] == 1


def test_love_network_comes_to_rest_at_a_target_and_gathers_it():
    """Braitenberg 'love' (uncrossed inhibitory) slows to a stop in front of the target."""
    # the target's edge starts 0.4 m ahead of the front; the approach slows exponentially
    ep = run(target_world(1.62), load_robot(), love(), 10.0)
    assert ep.metrics["gathered"] == 1
    (g,) = ep.events_of("gather")
    k = round(g.time / DT)
    x, _, th = ep.poses[k]
    front = x + 0.18 * math.cos(th)
    assert 1.62 - 0.04 - front <= GATHER_DISTANCE
    # at rest for the last 0.5 s: it moved less than 0.01 m/s * 0.5 s, at well under 0.02 m/s
    assert abs(ep.poses[k, 0] - ep.poses[k - 50, 0]) <= 2 * REST_RADIUS
    assert np.all(np.abs(ep.motors[k - 50 : k]) * 0.3 < 0.02)
    assert ep.metrics["collisions"] == 0
    assert ep.events[-1].kind == "end:all-gathered"


def test_touch_gathers_on_contact_without_stopping():
    ep = run(target_world(2.0, gather="touch"), load_robot(), constant(1.0, 1.0), 5.0)
    # body centre 1.08 + 0.3 t touches the target (centre 2.0) when 2.0 - x <= 0.14
    t_touch = (2.0 - 0.14 - 1.08) / 0.3
    (g,) = ep.events_of("gather")
    assert t_touch - 1e-9 <= g.time <= t_touch + DT + 1e-9
    assert np.all(np.diff(ep.poses[:, 0]) > 0)  # never stopped
    assert ep.metrics["gathered"] == 1
    assert ep.metrics["seconds"] == pytest.approx(g.time)


def test_touch_does_not_gather_at_rest_nearby():
    sim = simulator(target_world(2.0, gather="touch"))
    drive_then_stop(sim, 0.72, 200)  # front 0.06 m from the target's edge, no contact
    assert sim.gathered[0] == 0
    assert sim.longest_stall[0] == 0.0  # resting near a target is not a stall


def test_replace_moves_the_target_and_keeps_the_count():
    w = world(
        targets=[{"x": 2.0, "y": 2.0, "radius": 0.04}, {"x": 3.5, "y": 3.5, "radius": 0.04}],
        start=START,
        on_gather="replace",
    )
    sim = simulator(w, seed=4)
    drive_then_stop(sim, 0.72, 60)
    assert sim.gathered[0] == 1
    assert sim.present[0].all() and not sim.done[0]
    tx, ty = sim.targets.positions(sim.time, sim.scene.width, sim.scene.height)
    new = (tx[0, 0], ty[0, 0])
    assert math.dist(new, (2.0, 2.0)) > 0.3
    assert 0.04 <= new[0] <= 3.96 and 0.04 <= new[1] <= 3.96
    cx, cy = load_robot().body_centre(sim.pose[0])
    assert math.dist(new, (cx, cy)) >= 0.5
    assert (tx[0, 1], ty[0, 1]) == (3.5, 3.5)
    # the robot keeps resting, but the target has gone: no second gather
    drive(sim, 0.0, 0.0, 100)
    assert sim.gathered[0] == 1


def test_replace_with_touch_does_not_end_the_episode():
    w = world(
        targets=[{"x": 2.0, "y": 2.0}],
        start=START,
        gather="touch",
        on_gather="replace",
        walls=False,
    )
    ep = run(w, load_robot(), constant(1.0, 1.0), 4.0, seed=1)
    assert ep.metrics["targets"] == 1
    assert ep.metrics["seconds"] == pytest.approx(4.0)
    assert ep.metrics["gathered"] == 1 == len(ep.events_of("gather"))
    assert not ep.events_of("end")


def test_episode_ends_when_all_targets_are_gathered():
    w = world(
        targets=[{"x": 2.0, "y": 2.0}, {"x": 3.0, "y": 2.0}],
        start=START,
        gather="touch",
        walls=False,
    )
    ep = run(w, load_robot(), constant(1.0, 1.0), 6.0)
    g1, g2 = ep.events_of("gather")
    assert g1.index == 0 and g2.index == 1
    assert g2.time == pytest.approx(g1.time + 1.0 / 0.3, abs=DT + 1e-9)
    assert ep.metrics["gathered"] == 2 and ep.metrics["targets"] == 2
    assert ep.metrics["first_gather_time"] == pytest.approx(g1.time)
    assert ep.events[-1].kind == "end:all-gathered"
    assert ep.metrics["seconds"] == pytest.approx(g2.time)
    assert len(ep.poses) == round(g2.time / DT) + 1


def test_no_gather_metrics_when_nothing_gathered():
    ep = run(target_world(3.5), load_robot(), constant(0.0, 0.0), 1.0)
    assert ep.metrics["gathered"] == 0
    assert ep.metrics["first_gather_time"] is None


# ====================================================================== distance, coverage, stall
def test_distance_is_speed_times_time():
    ep = run(world(start=START, walls=False), load_robot(), constant(0.5, 0.5), 3.0)
    assert ep.metrics["distance"] == pytest.approx(0.45, abs=1e-9)
    assert ep.poses[-1, 0] == pytest.approx(1.45, abs=1e-9)
    assert ep.poses[-1, 1] == pytest.approx(2.0, abs=1e-12)
    reverse = run(world(start=START, walls=False), load_robot(), constant(-1.0, -1.0), 2.0)
    assert reverse.metrics["distance"] == pytest.approx(0.6, abs=1e-9)
    spin = run(world(start=START), load_robot(), constant(-1.0, 1.0), 2.0)
    assert spin.metrics["distance"] == pytest.approx(0.0, abs=1e-12)


def test_coverage_of_a_straight_run():
    # body centre from (0.38, 2.0) along +x for D = 3 m, in a 4 x 4 arena of 0.1 m cells
    w = world(start={"x": 0.30, "y": 2.0, "heading_deg": 0.0})
    ep = run(w, load_robot(), constant(1.0, 1.0), 10.0)
    r, dist, cells, area = 0.10, 3.0, 40 * 40, 0.01
    swept = 2 * r * dist / (area * cells)
    cov = ep.metrics["coverage"]
    assert cov == pytest.approx(swept, rel=0.10)
    # with the two end caps the estimate is closer still
    assert cov == pytest.approx((2 * r * dist + math.pi * r * r) / (area * cells), rel=0.03)


def test_coverage_of_staying_put_is_one_body():
    ep = run(world(start=START), load_robot(), constant(0.0, 0.0), 0.5)
    # cells whose centres lie within 0.1 m of the body centre (1.08, 2.0)
    expected = sum(
        1
        for i in range(40)
        for j in range(40)
        if math.hypot((i + 0.5) * 0.1 - 1.08, (j + 0.5) * 0.1 - 2.0) <= 0.1
    )
    assert ep.metrics["coverage"] == pytest.approx(expected / 1600)


def test_longest_stall_counts_rest_away_from_targets():
    sim = simulator(world(targets=[{"x": 3.5, "y": 3.5}], start=START))
    drive(sim, 1.0, 1.0, 100)
    drive(sim, 0.0, 0.0, 200)  # 2 s at rest
    drive(sim, 1.0, 1.0, 50)
    drive(sim, 0.0, 0.0, 100)  # 1 s at rest
    # the first step away still ends within REST_RADIUS of where it rested, so counts as rest
    assert sim.longest_stall[0] == pytest.approx(2.0 + DT, abs=1e-9)
    assert sim.gathered[0] == 0


def test_longest_stall_metric_from_run():
    ep = run(world(start=START), load_robot(), constant(0.0, 0.0), 1.5)
    assert ep.metrics["longest_stall"] == pytest.approx(1.5, abs=1e-9)
    moving = run(world(start=START), load_robot(), constant(0.2, 0.2), 1.5)
    assert moving.metrics["longest_stall"] == 0.0


# ====================================================================== sample and hold
def test_sensor_rate_sample_and_hold():
    sensors = [
        {"name": "obstacle_left", "kind": "obstacle", "direction_deg": 15, "rate_hz": 10},
        {"name": "obstacle_right", "kind": "obstacle", "direction_deg": -15},
        {"name": "target_left", "kind": "target", "direction_deg": 15, "rate_hz": 9},
        {"name": "target_right", "kind": "target", "direction_deg": -15},
    ]
    robot = load_robot({"sensors": sensors})
    w = world(targets=[{"x": 3.9, "y": 1.9}], **WALL_RUN)
    ep = run(w, robot, constant(0.5, 0.5), 2.0)
    rd = ep.readings
    assert len(rd) == 200
    changed = np.flatnonzero(np.diff(rd[:, 0]) != 0) + 1
    np.testing.assert_array_equal(changed, np.arange(10, 200, 10))  # every 10th step only
    # the every-step sensor changes at every step (the robot approaches the wall)
    assert np.all(np.diff(rd[:, 1]) > 0)
    # 9 Hz: frames at steps 0, 12, 23, 34, ...: 9 frames per second, held 11 or 12 steps
    frames = np.concatenate([[0], np.flatnonzero(np.diff(rd[:, 2]) != 0) + 1])
    assert len(frames[frames < 100]) == 9
    assert set(np.diff(frames)) <= {11, 12}
    assert np.all(rd[:, 3] > 0)


def test_controller_rate_sample_and_hold():
    robot = load_robot({"controller_rate_hz": 10})
    net = Network(
        "linear", list(INPUTS), [[-0.5, 0.0, 0.0, 0.0], [0.0, -0.2, 0.0, 0.0]], [0.6, 0.6]
    )
    ep = run(world(**WALL_RUN), robot, net, 2.0)
    out = ep.outputs
    changed = np.flatnonzero(np.any(np.diff(out, axis=0) != 0, axis=1)) + 1
    np.testing.assert_array_equal(changed, np.arange(10, 200, 10))
    # outputs are the network's response to the readings of the step it ran on
    for k in range(0, 200, 10):
        np.testing.assert_allclose(out[k], net.outputs(ep.readings[k]), atol=1e-12)
    np.testing.assert_array_equal(ep.motors, out)


# ====================================================================== moving objects
def bounce_by_hand(x, y, vx, vy, r, w, h, t, dt=1e-3):
    """Integrate straight motion in small steps, reflecting at the walls."""
    for _ in range(round(t / dt)):
        x, y = x + vx * dt, y + vy * dt
        if x > w - r:
            x, vx = 2 * (w - r) - x, -vx
        if x < r:
            x, vx = 2 * r - x, -vx
        if y > h - r:
            y, vy = 2 * (h - r) - y, -vy
        if y < r:
            y, vy = 2 * r - y, -vy
    return x, y


def test_bouncing_disc_matches_hand_integration():
    w = load_world(
        {
            "arena": {"width": 3.0, "height": 2.0},
            "obstacles": [
                {"shape": "disc", "x": 1.0, "y": 1.0, "radius": 0.2, "velocity": [0.7, 0.45]},
                {"shape": "disc", "x": 2.5, "y": 0.5, "radius": 0.1},
            ],
            "targets": [{"x": 0.5, "y": 1.5, "radius": 0.05, "velocity": [-0.3, 0.9]}],
            "start": {"x": 0.3, "y": 0.3},
        }
    )
    scene = Scene.from_worlds([w])
    for t in (0.0, 0.5, 1.7, 2.5, 4.0, 9.3):
        x, y = scene.discs.positions(t, scene.width, scene.height)
        hx, hy = bounce_by_hand(1.0, 1.0, 0.7, 0.45, 0.2, 3.0, 2.0, t)
        assert (x[0, 0], y[0, 0]) == pytest.approx((hx, hy), abs=1e-9)
        assert (x[0, 1], y[0, 1]) == (2.5, 0.5)  # the static one stays put
        tx, ty = scene.targets.positions(t, scene.width, scene.height)
        hx, hy = bounce_by_hand(0.5, 1.5, -0.3, 0.9, 0.05, 3.0, 2.0, t)
        assert (tx[0, 0], ty[0, 0]) == pytest.approx((hx, hy), abs=1e-9)


def test_sensors_see_a_moving_disc_where_it_is():
    mover = {"shape": "disc", "x": 2.0, "y": 0.5, "radius": 0.15, "velocity": [0.0, 0.4]}
    w = world(obstacles=[mover], start=START, walls=False)

    sim = simulator(w)
    for step in range(0, 600):
        r = sim.sense()
        if step % 50 == 0:
            hx, hy = bounce_by_hand(2.0, 0.5, 0.0, 0.4, 0.15, 4.0, 4.0, sim.time)
            frozen = world(
                obstacles=[{"shape": "disc", "x": hx, "y": hy, "radius": 0.15}],
                walls=False,
                start=START,
            )
            np.testing.assert_allclose(r[0], sense(frozen, load_robot(), sim.pose[0]), atol=1e-9)
        sim.step(np.zeros((1, 2)))
    assert sim.collisions[0] == 0


def test_waypoint_loops():
    loop = [[3.0, 1.0], [3.0, 3.0], [1.0, 3.0]]  # a 2 m square from (1, 1): length 8 m
    w = world(
        targets=[
            {"x": 1.0, "y": 1.0, "speed": 0.2, "waypoints": loop},
            {"x": 0.5, "y": 0.5, "speed": 0.1, "waypoints": [[0.5, 1.5]]},  # there and back
        ],
        start={"x": 2.0, "y": 2.0},
    )
    scene = Scene.from_worlds([w])

    def at(t):
        x, y = scene.targets.positions(t, scene.width, scene.height)
        return (x[0, 0], y[0, 0]), (x[0, 1], y[0, 1])

    period = 8.0 / 0.2
    for n in (1, 2, 3):
        a, b = at(n * period)
        assert a == pytest.approx((1.0, 1.0), abs=1e-9)
        assert b == pytest.approx((0.5, 0.5), abs=1e-9)
    for k, corner in enumerate(loop, start=1):
        assert at(k * 2.0 / 0.2)[0] == pytest.approx(tuple(corner), abs=1e-9)
    assert at(5.0)[0] == pytest.approx((2.0, 1.0), abs=1e-9)  # half way along the first leg
    assert at(35.0)[0] == pytest.approx((1.0, 2.0), abs=1e-9)  # half way along the last leg
    assert at(10.0)[1] == pytest.approx((0.5, 1.5), abs=1e-9)  # the far end
    assert at(15.0)[1] == pytest.approx((0.5, 1.0), abs=1e-9)  # on the way back


# ====================================================================== first-order motors
@pytest.mark.parametrize("dt", [0.01, 0.001])
def test_first_order_wheels_exact_but_distance_within_half_a_step(dt):
    """Wheel speeds follow 1 - exp(-t/tau) exactly at any dt. The pose is integrated with the
    step's end speed held over the step, so the distance of a start from rest overshoots the
    exact integral V (t - tau (1 - exp(-t/tau))) by at most V dt / 2 (1.5 mm at 10 ms)."""
    robot = load_robot({"motor": {"model": "first_order", "tau": 0.4}})
    w = world(start=START, walls=False)
    rng = np.random.default_rng(0)
    sim = Simulator(Scene.from_worlds([w]), robot, [rng], dt=dt)
    steps = round(1.0 / dt)
    drive(sim, 1.0, 1.0, steps)
    v, tau, t = 0.3, 0.4, steps * dt
    assert sim.wheels[0] == pytest.approx(v * (1 - math.exp(-t / tau)), abs=1e-9)
    exact = v * (t - tau * (1 - math.exp(-t / tau)))
    assert 0.0 <= sim.distance[0] - exact <= v * dt / 2 + 1e-9
    assert sim.pose[0, 0] - 1.0 == pytest.approx(sim.distance[0], abs=1e-12)


def test_run_batch_needs_one_controller_per_world():
    world = load_world({"arena": {"width": 4.0, "height": 4.0}})
    net = Network("linear", ["target_left", "target_right"], np.zeros((2, 2)), [0.5, 0.5])
    with pytest.raises(ValueError, match="one controller per world"):
        run_batch([world, world], load_robot(), [net], 1.0, [0, 1])
