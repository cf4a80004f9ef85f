"""The compiled arena placer lays out exactly what the Python placer does, seed for seed."""

from __future__ import annotations

import numpy as np
import pytest

from huntgather.evaluation import random_world
from huntgather.world import PlacementError, World, _Placer, load_world


def python_populate(world: World, rng: np.random.Generator) -> World:
    """World.populate with the Python placer only."""
    spec = world.config.random
    placer = _Placer(world.config, rng)
    obstacles = [placer.obstacle(spec) for _ in range(spec.obstacles)]
    targets = [placer.target(spec) for _ in range(spec.targets)]
    return world._with(obstacles, targets)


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
            "random": {"obstacles": 3, "targets": 1, "obstacle_radius": [0.3, 0.6]},
        }
    ),
}


@pytest.mark.parametrize("name", list(WORLDS))
def test_compiled_placer_matches_the_python_placer(name):
    """Same objects, same errors, and the generator left at the same place, over many seeds."""
    world = WORLDS[name]
    for seed in range(300):
        assert outcome(World.populate, world, seed) == outcome(python_populate, world, seed)


def test_some_seeds_cannot_be_laid_out():
    crowded = [outcome(World.populate, WORLDS["crowded"], s)[0] for s in range(60)]
    small = [outcome(World.populate, WORLDS["too small"], s)[0] for s in range(20)]
    assert any(isinstance(m, str) and "could not place" in m for m in crowded)
    assert any(isinstance(m, str) and "does not fit" in m for m in small)
