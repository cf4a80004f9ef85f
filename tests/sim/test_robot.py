"""Robot kinematics and motor models against closed forms (SPEC "The robot").

The unicycle is integrated exactly over each step, so a motion must come out the same whether it
is done in one step or cut into many (equal or arbitrary) steps, to 1e-9 m.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from huntgather import DT, load_robot
from huntgather.sim.robot import integrate

TOL = 1e-9
WHEEL_BASE = 0.20

speeds = st.floats(-0.3, 0.3, allow_nan=False)
durations = st.floats(0.05, 20.0, allow_nan=False)
headings = st.floats(-4 * math.pi, 4 * math.pi, allow_nan=False)
positions = st.floats(-5.0, 5.0, allow_nan=False)
seeds = st.integers(0, 2**32 - 1)


def drive(pose, left, right, dts, wheel_base=WHEEL_BASE):
    """Integrate step by step; returns every pose, (len(dts) + 1, 3)."""
    out = [np.asarray(pose, dtype=float)]
    for dt in dts:
        out.append(integrate(out[-1], np.float64(left), np.float64(right), wheel_base, dt))
    return np.array(out)


def cuts(total, n, rng=None):
    """n step lengths summing to total: equal, or (with rng) arbitrary."""
    if rng is None:
        return [total / n] * n
    w = rng.dirichlet(np.ones(n))
    return list(w * total)


def closed_form(pose, left, right, t, wheel_base=WHEEL_BASE):
    """The analytic pose after t seconds (a different formula from the code's chord/sinc)."""
    x0, y0, th0 = pose
    v = 0.5 * (left + right)
    w = (right - left) / wheel_base
    if w == 0.0:
        return np.array([x0 + v * t * math.cos(th0), y0 + v * t * math.sin(th0), th0])
    radius = v / w  # = L/2 (vr + vl) / (vr - vl)
    cx, cy = x0 - radius * math.sin(th0), y0 + radius * math.cos(th0)
    th = th0 + w * t
    return np.array([cx + radius * math.sin(th), cy - radius * math.cos(th), th])


# ------------------------------------------------------------------ straight line, equal wheels
@given(positions, positions, headings, speeds, durations, st.integers(1, 1000), seeds)
def test_straight_line(x, y, th, v, total, n, seed):
    pose = (x, y, th)
    expected = np.array([x + v * total * math.cos(th), y + v * total * math.sin(th), th])
    for dts in (cuts(total, n), cuts(total, n, np.random.default_rng(seed))):
        path = drive(pose, v, v, dts)
        np.testing.assert_allclose(path[-1], expected, rtol=0, atol=TOL)
        # every intermediate pose is on the line, at the travelled distance
        t = np.concatenate([[0.0], np.cumsum(dts)])
        np.testing.assert_allclose(path[:, 0], x + v * t * math.cos(th), rtol=0, atol=TOL)
        np.testing.assert_allclose(path[:, 1], y + v * t * math.sin(th), rtol=0, atol=TOL)
        np.testing.assert_array_equal(path[:, 2], th)


# ------------------------------------------------------------------ spin on the spot
@given(positions, positions, headings, speeds, durations, st.integers(1, 1000), seeds)
def test_spin_on_the_spot(x, y, th, v, total, n, seed):
    w = 2 * v / WHEEL_BASE  # right = v, left = -v
    for dts in (cuts(total, n), cuts(total, n, np.random.default_rng(seed))):
        path = drive((x, y, th), -v, v, dts)
        np.testing.assert_allclose(path[:, 0], x, rtol=0, atol=TOL)
        np.testing.assert_allclose(path[:, 1], y, rtol=0, atol=TOL)
        t = np.concatenate([[0.0], np.cumsum(dts)])
        np.testing.assert_allclose(path[:, 2], th + w * t, rtol=0, atol=TOL)


# ------------------------------------------------------------------ constant-curvature arc
@given(
    positions,
    positions,
    headings,
    speeds,
    speeds,
    durations,
    st.integers(1, 1000),
    seeds,
)
def test_arc_lies_on_the_circle(x, y, th, vl, vr, total, n, seed):
    if abs(vr - vl) < 0.01:  # keep R below ~6 m so that the circle test is well conditioned
        vr = vl + (0.01 if vr >= vl else -0.01)
    radius = WHEEL_BASE / 2 * (vr + vl) / (vr - vl)
    cx, cy = x - radius * math.sin(th), y + radius * math.cos(th)
    end = closed_form((x, y, th), vl, vr, total)
    for dts in (cuts(total, n), cuts(total, n, np.random.default_rng(seed))):
        path = drive((x, y, th), vl, vr, dts)
        np.testing.assert_allclose(
            np.hypot(path[:, 0] - cx, path[:, 1] - cy), abs(radius), rtol=0, atol=TOL
        )
        np.testing.assert_allclose(path[-1], end, rtol=0, atol=TOL)


@pytest.mark.parametrize("n", [1, 10, 1000, 10000])
@pytest.mark.parametrize(
    ("vl", "vr"),
    [(0.1, 0.1), (-0.2, 0.2), (0.3, -0.3), (0.1, 0.3), (0.3, 0.05), (-0.25, 0.1), (0.0, 0.3)],
)
def test_one_step_equals_many_steps(vl, vr, n):
    """The same motion as 1, 10, 1000 or 10000 steps of the same total time (and cut at random)."""
    pose, total = (0.7, -1.3, 0.4), 7.0
    expected = closed_form(pose, vl, vr, total)
    one = drive(pose, vl, vr, [total])[-1]
    np.testing.assert_allclose(one, expected, rtol=0, atol=TOL)
    for dts in (cuts(total, n), cuts(total, n, np.random.default_rng(n))):
        np.testing.assert_allclose(drive(pose, vl, vr, dts)[-1], one, rtol=0, atol=TOL)


def test_integrate_broadcasts_over_a_batch():
    """Many poses and wheel speeds at once give the same as one at a time."""
    rng = np.random.default_rng(3)
    poses = rng.uniform(-1, 1, (50, 3))
    left, right = rng.uniform(-0.3, 0.3, 50), rng.uniform(-0.3, 0.3, 50)
    batch = integrate(poses, left, right, WHEEL_BASE, 0.37)
    for i in range(50):
        np.testing.assert_allclose(
            batch[i], closed_form(poses[i], left[i], right[i], 0.37), rtol=0, atol=TOL
        )


def test_known_quarter_circle():
    """Left wheel still, right at 0.3: a quarter turn about the left wheel, by hand."""
    w = 0.3 / WHEEL_BASE
    t = (math.pi / 2) / w
    end = drive((0.0, 0.0, 0.0), 0.0, 0.3, cuts(t, 100))[-1]
    # R = L/2 = 0.1, centre (0, 0.1): after a quarter turn the axle is at (0.1, 0.1)
    np.testing.assert_allclose(end, [0.1, 0.1, math.pi / 2], rtol=0, atol=TOL)


# ------------------------------------------------------------------ motor models
@given(st.lists(st.floats(-5.0, 5.0, allow_nan=False), min_size=2, max_size=2))
def test_ideal_motors_follow_at_once_with_clipping(u):
    robot = load_robot()
    wheels = np.array([0.123, -0.2])
    out = robot.motor_response(wheels, np.array(u))
    expected = [0.30 * max(-1.0, min(1.0, ui)) for ui in u]
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-15)


def test_ideal_motor_scale_is_max_wheel_speed():
    robot = load_robot({"max_wheel_speed": 0.5})
    out = robot.motor_response(np.zeros(2), np.array([0.5, -2.0]))
    np.testing.assert_allclose(out, [0.25, -0.5], rtol=0, atol=1e-15)


def first_order_response(robot, u, dt, steps):
    wheels = np.zeros(2)
    out = [wheels]
    for _ in range(steps):
        wheels = robot.motor_response(wheels, np.array(u, dtype=float), dt)
        out.append(wheels)
    return np.array(out)


@pytest.mark.parametrize("tau", [0.4, 0.1, 1.3])
def test_first_order_step_response_closed_form(tau):
    robot = load_robot({"motor": {"model": "first_order", "tau": tau}})
    u = [1.0, -0.6]
    resp = first_order_response(robot, u, DT, 300)
    for t in (0.01, 0.1, 0.4, 0.5, 1.0, 2.0, 3.0):
        k = round(t / DT)
        expected = 0.30 * np.array(u) * (1.0 - math.exp(-k * DT / tau))
        np.testing.assert_allclose(resp[k], expected, rtol=0, atol=TOL)
    # a wheel never overshoots its command
    assert np.all(np.abs(resp) <= 0.30 * np.abs(u) + 1e-15)


def test_first_order_does_not_depend_on_dt():
    robot = load_robot({"motor": {"model": "first_order", "tau": 0.4}})
    coarse = first_order_response(robot, [0.8, 0.8], 0.01, 200)
    fine = first_order_response(robot, [0.8, 0.8], 0.001, 2000)
    for t in (0.05, 0.2, 0.4, 1.0, 2.0):
        kc, kf = round(t / 0.01), round(t / 0.001)
        exact = 0.30 * 0.8 * (1.0 - math.exp(-t / 0.4))
        np.testing.assert_allclose(coarse[kc], exact, rtol=0, atol=TOL)
        np.testing.assert_allclose(fine[kf], exact, rtol=0, atol=TOL)
        np.testing.assert_allclose(coarse[kc], fine[kf], rtol=0, atol=TOL)


def test_first_order_clips_commands_and_decays_to_a_new_command():
    robot = load_robot({"motor": {"model": "first_order", "tau": 0.4}})
    resp = first_order_response(robot, [3.0, -3.0], DT, 100)  # clipped to +-1
    np.testing.assert_allclose(resp[100], 0.3 * np.array([1, -1]) * (1 - math.exp(-1 / 0.4)))
    # then a zero command: exponential decay from where it was
    start = resp[100].copy()
    wheels = start
    for _ in range(50):
        wheels = robot.motor_response(wheels, np.zeros(2), DT)
    np.testing.assert_allclose(wheels, start * math.exp(-0.5 / 0.4), rtol=0, atol=TOL)


# ------------------------------------------------------------------ body geometry
@pytest.mark.parametrize("th", [0.0, 0.3, math.pi / 2, -2.5, 7.0])
def test_body_centre_and_front(th):
    robot = load_robot({"body_radius": 0.12, "body_offset": 0.05})
    pose = np.array([1.5, -0.5, th])
    cx, cy = robot.body_centre(pose)
    fx, fy = robot.front(pose)
    assert cx == pytest.approx(1.5 + 0.05 * math.cos(th), abs=1e-15)
    assert cy == pytest.approx(-0.5 + 0.05 * math.sin(th), abs=1e-15)
    assert fx == pytest.approx(1.5 + 0.17 * math.cos(th), abs=1e-15)
    assert fy == pytest.approx(-0.5 + 0.17 * math.sin(th), abs=1e-15)


def test_default_geometry_and_batch_shapes():
    robot = load_robot()
    poses = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, math.pi / 2]])
    cx, cy = robot.body_centre(poses)
    fx, fy = robot.front(poses)
    np.testing.assert_allclose(cx, [0.08, 1.0], atol=1e-15)
    np.testing.assert_allclose(cy, [0.0, 2.08], atol=1e-15)
    np.testing.assert_allclose(fx, [0.18, 1.0], atol=1e-15)
    np.testing.assert_allclose(fy, [0.0, 2.18], atol=1e-15)
    # the default sensors are mounted at the front of the body
    np.testing.assert_allclose(robot.mount, [[0.18, 0.0]] * 4)


def test_a_body_that_does_not_fit_in_the_arena_is_refused_in_one_line():
    import huntgather as hg

    world = hg.load_world({"arena": {"width": 4.0, "height": 4.0}})
    big = hg.load_robot({"body_radius": 2.0})
    net = hg.load_controller("paper-fig2")
    for call in (
        lambda: hg.run(world, big, net, 1.0),
        lambda: hg.run_batch([world], big, net, 1.0, [0]),
    ):
        with pytest.raises(
            ValueError, match=r"radius 2 m\) does not fit in the arena \(4 m x 4 m\)"
        ):
            call()
    hg.run(world, hg.load_robot({"body_radius": 1.9}), net, 0.1)  # just fits
