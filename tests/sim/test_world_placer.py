"""The compiled arena placer lays out exactly what the Python placer does, seed for seed, and
its layouts run as arrays (Scene.from_layouts, evaluation) as the populated worlds do."""

from __future__ import annotations

import contextlib
import dataclasses

import numpy as np
import pytest

from huntgather import load_controller, load_robot, run_batch
from huntgather.evaluate.evaluation import random_world, run_seeds
from huntgather.sim.moving import DiscArrays
from huntgather.sim.scene import Scene
from huntgather.sim.world import (
    PlacementError,
    World,
    _Placer,
    load_world,
    random_discs,
    random_discs_of_seeds,
)


def python_populate(world: World, rng: np.random.Generator) -> World:
    """World.populate with the Python placer only."""
    return world._with(*_Placer(world.config, rng, world.source).place_all(world.config.random))


def outcome(populate, world: World, seed: int) -> tuple[object, float]:
    """The layout (or the error's message) from a seed, and the generator's next draw."""
    rng = np.random.default_rng(seed)
    try:
        placed: object = populate(world, rng).config.model_dump()
    except PlacementError as err:
        placed = str(err)
    return placed, rng.random()


WORLDS = {
    "bench": random_world(12, 4),
    "crowded": random_world(20, 6),
    "fixed objects": load_world(
        {
            "arena": {"width": 3.0, "height": 5.0},
            "obstacles": [
                {"shape": "disc", "x": 1.0, "y": 1.0, "radius": 0.3},
                {"shape": "segment", "from": [2.0, 1.0], "to": [2.5, 4.0]},
                {"shape": "polygon", "points": [[0.5, 3.0], [1.2, 3.1], [0.9, 3.8]]},
            ],
            "targets": [{"x": 2.0, "y": 4.5}],
            "random": {"obstacles": 8, "targets": 3, "clearance": 0.2},
        }
    ),
    "too small": load_world(
        {
            "arena": {"width": 1.0, "height": 1.0},
            "random": {
                "obstacles": 3,
                "targets": 1,
                "obstacle_radius": [0.3, 0.6],
                "clearance": 0.1,
            },
        }
    ),
}


@pytest.mark.parametrize("name", list(WORLDS))
def test_compiled_placer_matches_the_python_placer(name):
    """Same objects, same errors, and the generator left at the same place, over many seeds."""
    world = WORLDS[name]
    for seed in range(300):
        assert outcome(World.populate, world, seed) == outcome(python_populate, world, seed)


@pytest.mark.parametrize("name", ["bench", "crowded", "fixed objects"])
def test_layouts_of_many_seeds_at_once(name):
    world = WORLDS[name]
    layouts, fits = random_discs_of_seeds(world.config, list(range(100)))
    for seed, (placed, ok) in enumerate(zip(layouts, fits, strict=True)):
        want = outcome(python_populate, world, seed)[0]
        assert ok == (not isinstance(want, str))
        if ok:
            assert world.with_discs(placed).config.model_dump() == want


def test_some_seeds_cannot_be_laid_out():
    crowded = [outcome(World.populate, WORLDS["crowded"], s)[0] for s in range(60)]
    small = [outcome(World.populate, WORLDS["too small"], s)[0] for s in range(20)]
    assert any(isinstance(m, str) and "could not place" in m for m in crowded)
    assert any(isinstance(m, str) and "does not fit" in m for m in small)


#: Worlds whose layouts are packed straight into scenes: fixed objects of every kind, moving
#: fixed discs, and no random obstacles at all (the disc arrays' padding).
SCENE_WORLDS = {
    "fixed objects": WORLDS["fixed objects"],
    "bench": WORLDS["bench"],
    "moving discs": load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "obstacles": [
                {"shape": "disc", "x": 2.0, "y": 2.0, "radius": 0.2, "velocity": [0.1, 0.05]},
                {
                    "shape": "disc",
                    "x": 3.0,
                    "y": 1.0,
                    "radius": 0.2,
                    "waypoints": [[3.0, 3.0]],
                    "speed": 0.2,
                },
            ],
            "random": {"obstacles": 4, "targets": 2},
        }
    ),
    "targets only": load_world(
        {"arena": {"width": 3.0, "height": 3.0}, "random": {"obstacles": 0, "targets": 2}}
    ),
}


@pytest.mark.parametrize("name", list(SCENE_WORLDS))
def test_scene_from_layouts_equals_the_scene_of_the_worlds(name):
    """Layout arrays packed straight into a scene give the arrays of the populated worlds."""
    world = SCENE_WORLDS[name]
    placed = [random_discs(world.config, np.random.default_rng(s)) for s in (1, 2, 5)]
    direct = Scene.from_layouts(world, np.stack(placed))
    worlds = Scene.from_worlds([world.with_discs(p) for p in placed])
    for got, want in zip(direct.arrays, worlds.arrays, strict=True):
        assert got.dtype == want.dtype
        np.testing.assert_array_equal(got, want)
    for part in ("discs", "targets"):
        for field in dataclasses.fields(DiscArrays):
            got, want = (
                getattr(getattr(direct, part), field.name),
                getattr(getattr(worlds, part), field.name),
            )
            assert got.dtype == want.dtype, f"{part}.{field.name}"
            np.testing.assert_array_equal(got, want, err_msg=f"{part}.{field.name}")
    np.testing.assert_array_equal(direct.starts, worlds.starts)


def test_evaluation_rows_from_layouts_equal_run_batch():
    """run_seeds' array path gives the rows of run_batch on populated worlds, unplaced kept."""
    robot, net = load_robot(), load_controller("paper-fig2")
    world = random_world(14, 4)
    seeds = list(range(30))
    rows = run_seeds(world, robot, net, 2.0, seeds)
    placed = []
    for s in seeds:
        with contextlib.suppress(PlacementError):
            placed.append((s, world.populate(np.random.default_rng(s))))
    assert 0 < len(placed) < len(seeds)
    eps = run_batch([w for _, w in placed], robot, net, 2.0, [s for s, _ in placed])
    want = dict(zip([s for s, _ in placed], [e.metrics for e in eps], strict=True))
    assert [r["seed"] for r in rows] == seeds
    assert [r["placed"] for r in rows] == [s in want for s in seeds]
    assert all(r["metrics"] == want.get(r["seed"]) for r in rows)
