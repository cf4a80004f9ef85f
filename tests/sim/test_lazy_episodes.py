"""run_batch's fused result: a list-like sequence whose episodes are built on first access."""

from __future__ import annotations

import math

from huntgather import load_controller, load_robot, run_batch
from huntgather.evaluate.engine_benchmarks import layouts
from huntgather.sim.lazy_episodes import LazyEpisodes
from huntgather.sim.robot import group_wedge
from huntgather.sim.world import World


def test_lazy_episodes_behave_as_a_list():
    robot, net = load_robot(), load_controller("paper-fig2")
    worlds = layouts(4)
    eps = run_batch(worlds, robot, net, 2.0, [0, 1, 2, 3], record=False)
    assert isinstance(eps, LazyEpisodes) and len(eps) == 4
    metrics = eps.metrics_list()
    assert metrics == [e.metrics for e in eps]
    first, *_, last = eps
    assert eps[0] is first and eps[-1] is last and eps[1:3] == [eps[1], eps[2]]
    alone = run_batch(worlds[2:3], robot, net, 2.0, [2], record=False)[0]
    eps[0] = alone
    assert eps[0] is alone and eps.metrics_list()[0] == alone.metrics
    del eps[1]
    assert len(eps) == 3 and eps[1].metrics == metrics[2]
    eps.append(alone)
    assert eps[-1] is alone and eps == list(eps)
    assert eps._build is None  # every episode built: the batch arrays are let go


def test_group_wedge_is_the_narrowest_around_every_beam():
    deg = math.radians
    right, span = group_wedge([(deg(15), deg(60)), (deg(-15), deg(60))])
    assert math.isclose(right, deg(-45)) and math.isclose(span, deg(90))
    right, span = group_wedge([(deg(170), deg(20)), (deg(-170), deg(20))])
    assert math.isclose(right % math.tau, deg(160)) and math.isclose(span, deg(40))
    _, span = group_wedge([(0.0, deg(60)), (deg(120), deg(60)), (deg(240), deg(60))])
    assert span > math.pi  # too wide: the kernel tests every object


def test_repeated_worlds_run_as_their_copies():
    """A batch that repeats world objects (packed once, indexed) gives what copies give."""
    robot, net = load_robot(), load_controller("paper-fig2")
    a, b = layouts(2)
    repeated = run_batch([a, b, a, b, a], robot, net, 3.0, [0, 1, 2, 3, 4], record=False)
    copies = [World(w.config) for w in (a, b, a, b, a)]
    separate = run_batch(copies, robot, net, 3.0, [0, 1, 2, 3, 4], record=False)
    assert [e.metrics for e in repeated] == [e.metrics for e in separate]
    assert [e.events for e in repeated] == [e.events for e in separate]
    assert [e.world for e in repeated] == [a, b, a, b, a]
