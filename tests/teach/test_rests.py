"""Keeping the person's rests at a ball: least squares under one condition, and where it is used.

The oracle is the constrained least-squares problem solved directly with numpy (its KKT
system), not the projection the learner makes.
"""

from __future__ import annotations

import numpy as np
import pytest

import huntgather as hg
from huntgather.live.session import LiveSession
from huntgather.sim.simulator import GATHER_DISTANCE
from huntgather.teach.least_squares import RecursiveLeastSquares
from huntgather.teach.recording import load_recording
from huntgather.teach.replay import replay
from huntgather.teach.scripted import blank_network
from huntgather.teach.settings import STILL, TeachingSettings, at_rest, target_columns

DELTA = 100.0


def _kkt(x, z, weight, kept, start_w, start_b):
    """min sum_k s_k |z_k - W x_k - b|^2 + |theta - theta_0|^2 / delta, mean over kept = mean z."""
    x1 = np.hstack([x, np.ones((len(x), 1))])
    a = (x1 * weight[:, None]).T @ x1 + np.eye(x1.shape[1]) / DELTA
    c = x1[kept].mean(axis=0)
    out = []
    for u in range(z.shape[1]):
        theta0 = np.append(start_w[u], start_b[u])
        rhs = (x1 * weight[:, None]).T @ z[:, u] + theta0 / DELTA
        k = np.zeros((len(c) + 1, len(c) + 1))
        k[:-1, :-1], k[:-1, -1], k[-1, :-1] = a, c, c
        out.append(np.linalg.solve(k, np.append(rhs, z[kept, u].mean()))[:-1])
    return np.array(out)


@pytest.mark.parametrize("weighted", [False, True])
def test_kept_samples_give_the_constrained_least_squares_fit(weighted) -> None:
    rng = np.random.default_rng(3)
    x = rng.uniform(0, 1, (400, 4))
    z = np.column_stack([1 - x[:, 2] ** 3, 1 - x[:, 3] ** 2]) + rng.normal(0, 0.05, (400, 2))
    kept = x[:, 2] > 0.9
    weight = 1 + 30 * x[:, :2].max(axis=1) if weighted else np.ones(len(x))
    rls = RecursiveLeastSquares(delta=DELTA)
    for k in range(0, 400, 37):  # in pieces, as teaching hands samples over
        rls.partial_fit(x[k : k + 37], z[k : k + 37], sample_weight=weight[k : k + 37],
                        kept=kept[k : k + 37])  # fmt: skip
    want = _kkt(x, z, weight, kept, np.zeros((2, 4)), np.zeros(2))
    np.testing.assert_allclose(rls.coef_, want[:, :4], atol=1e-9)
    np.testing.assert_allclose(rls.intercept_, want[:, 4], atol=1e-9)
    # the condition holds: over the kept samples the mean output is the mean target
    np.testing.assert_allclose(rls.predict(x[kept]).mean(axis=0), z[kept].mean(axis=0), atol=1e-9)
    plain = RecursiveLeastSquares(delta=DELTA).partial_fit(x, z, sample_weight=weight)
    assert not np.allclose(plain.predict(x[kept]).mean(axis=0), z[kept].mean(axis=0), atol=1e-3)
    np.testing.assert_array_equal(rls.errors_, plain.errors_)  # it learns by the same steps


def test_no_kept_sample_is_plain_least_squares_and_bad_masks_are_refused() -> None:
    rng = np.random.default_rng(4)
    x, z = rng.uniform(0, 1, (50, 4)), rng.uniform(-1, 1, (50, 2))
    none = RecursiveLeastSquares().partial_fit(x, z, kept=np.zeros(50, bool))
    plain = RecursiveLeastSquares().partial_fit(x, z)
    np.testing.assert_array_equal(none.coef_, plain.coef_)
    with pytest.raises(ValueError, match="kept must be 50 booleans"):
        RecursiveLeastSquares().partial_fit(x, z, kept=np.zeros(49, bool))
    with pytest.raises(ValueError, match="kept must be 50 booleans"):
        RecursiveLeastSquares().partial_fit(x, z, kept=np.zeros(50))


def test_at_rest_is_standing_still_within_the_gather_distance() -> None:
    robot = hg.load_robot()
    sensors = {s.name: (s.kind, s.range, s.output) for s in robot.config.sensors}
    inputs = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
    columns, near = target_columns(sensors, inputs)
    assert columns == [2, 3]
    np.testing.assert_allclose(near, 1 - GATHER_DISTANCE / 1.0)  # the default 1 m range
    gate = 1 - GATHER_DISTANCE
    x = np.array([[0, 0, gate, 0], [0, 0, 0, gate - 1e-9], [0.9, 0, 0.99, 0.2], [0, 0, 0.99, 0.99]])
    z = np.array([[0, 0], [0, 0], [STILL - 1e-9, -(STILL - 1e-9)], [STILL, 0]])
    np.testing.assert_array_equal(at_rest(x, z, columns, near), [True, False, True, False])
    # a sensor that does not see as far as the gather distance: anything it sees is that near
    short = {"target_left": ("target", 0.1, "proximity")}
    cols, near_short = target_columns(short, ["target_left"])
    assert near_short.tolist() == [0.0]
    still = np.zeros((3, 2))
    np.testing.assert_array_equal(
        at_rest(np.array([[0.0], [0.01], [1.0]]), still, cols, near_short), [False, True, True]
    )


def test_keep_rests_needs_target_sensors_that_read_distance() -> None:
    """CORGI's vision reports presence only: its readings say nothing of a ball's distance."""
    corgi = hg.load_robot("robots/corgi.yaml")
    sensors = {s.name: (s.kind, s.range, s.output) for s in corgi.config.sensors}
    assert target_columns(sensors, list(sensors))[0] == []
    net = hg.load_controller("corgi-fig7")
    settings = TeachingSettings(rule="least-squares", eta=1.0, keep_rests=True)
    from huntgather.teach.online import Learning

    linear = hg.Network("linear", net.inputs, np.zeros(net.weights.shape), np.zeros(4),
                        motors=net.motors)  # fmt: skip
    with pytest.raises(ValueError, match="keep_rests needs a target sensor that reads distance"):
        Learning(corgi, linear, settings, np.random.default_rng(0))


def test_keep_rests_is_a_least_squares_option() -> None:
    with pytest.raises(ValueError, match="keep_rests is a least-squares option"):
        TeachingSettings(rule="widrow-hoff", eta=0.01, keep_rests=True)
    kept = TeachingSettings(rule="least-squares", eta=1.0, keep_rests=True)
    assert kept.learning["keep_rests"] is True
    assert "keep_rests" not in TeachingSettings(rule="least-squares", eta=1.0).learning


ROOM = {
    "arena": {"width": 4.0, "height": 4.0},
    "obstacles": [{"shape": "disc", "x": 3.0, "y": 3.2, "radius": 0.3}],
    "targets": [{"x": 2.4, "y": 2.0}],
    "start": {"x": 0.8, "y": 2.0, "heading_deg": 0},
}


def _demonstrate(session: LiveSession) -> None:
    """Drive at a ball, slowing as a person does, and rest beside it; then drive on."""
    while session.readings[2:].max() < 0.9 and session.time < 10:
        session.step(np.array([1.0, 1.0]) * (1.1 - session.readings[2:].max()))
    for _ in range(80):
        session.step(np.array([0.0, 0.0]))
    for _ in range(200):
        session.step(np.array([0.6, 0.9]))


def test_a_lesson_keeping_rests_records_and_replays_them(tmp_path) -> None:
    world, robot = hg.load_world(ROOM), hg.load_robot(None)
    path = tmp_path / "rests.jsonl"
    s = LiveSession(world, robot, blank_network("linear"), "least-squares", 1.0, record=path,
                    obstacle_weight=30.0, options={"keep_rests": True})  # fmt: skip
    _demonstrate(s)
    assert s.learning.learner.n_kept_ > 20 and s.gathered == 1  # it rested at the ball
    plain = LiveSession(world, robot, blank_network("linear"), "least-squares", 1.0,
                        obstacle_weight=30.0)  # fmt: skip
    _demonstrate(plain)
    s.close()
    rec = load_recording(path)
    assert rec.header["notes"]["learning"]["keep_rests"] is True
    # the same samples, learned once without and once with the condition
    np.testing.assert_array_equal(rec.x, np.array(plain.learning.log["x"]))
    assert not np.allclose(plain.network.bias, s.network.bias)
    again = replay(rec)
    np.testing.assert_array_equal(again.network.weights, s.network.weights)
    np.testing.assert_array_equal(again.network.bias, s.network.bias)
    kept = plain.learning.relearned(keep_rests=True)
    np.testing.assert_array_equal(kept.weights, s.network.weights)  # the same lesson, exactly
    np.testing.assert_array_equal(kept.bias, s.network.bias)
