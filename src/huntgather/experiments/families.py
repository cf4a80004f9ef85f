"""Three families of unseen test worlds for taught controllers, fixed before any teaching.

- ``discs4``: the 4 m arena of the evaluations (6 random disc obstacles, 4 balls).
- ``polys4``: the 4 m arena with 2 random wall segments (0.6-1.2 m long, at least 0.9 m from the
  start) and 6 random obstacles of which about a third are convex polygons, 4 balls.
- ``large7``: a 7 m arena with 14 random disc obstacles and 8 balls.

paper-fig2 gathers more than 0.3 balls a minute on each (the report measures it). Every world
is laid out from its seed; the test seeds (`TEST_SEEDS` onward) are far from the teaching
worlds' seeds and from the live score's arenas.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from huntgather.evaluate.evaluation import random_world, run_seeds
from huntgather.sim.network import Network
from huntgather.sim.robot import Robot
from huntgather.sim.runner import run_batch
from huntgather.sim.world import World, load_world

__all__ = ["FAMILIES", "TEST_SEEDS", "rates", "rates_of", "world_of"]

FAMILIES = ("discs4", "polys4", "large7")
#: The first test world's seed.
TEST_SEEDS = 100_000
#: Networks run together in one batch by `rates_of`.
BATCH = 24
LARGE = {"name": "large7", "arena": {"width": 7.0, "height": 7.0}}


def _polys_world(seed: int) -> World:
    """A polys4 world: its two wall segments drawn from the seed, the rest placed at run time."""
    g = np.random.default_rng([seed, 77])
    segments: list[dict] = []
    while len(segments) < 2:
        cx, cy = g.uniform(0.8, 3.2, 2)
        if math.hypot(cx - 0.5, cy - 0.5) < 0.9:
            continue
        length, angle = g.uniform(0.6, 1.2), g.uniform(0, math.pi)
        dx, dy = 0.5 * length * math.cos(angle), 0.5 * length * math.sin(angle)
        segments.append({"shape": "segment", "from": [cx - dx, cy - dy], "to": [cx + dx, cy + dy]})
    return load_world(
        {
            "name": f"polys4-{seed}",
            "arena": {"width": 4.0, "height": 4.0},
            "obstacles": segments,
            "random": {"obstacles": 6, "targets": 4, "polygons": True},
        }
    )


def world_of(family: str, seed: int) -> World:
    """The world of a family that the seed lays out (random objects placed at run time)."""
    if family == "discs4":
        return random_world(6, 4)
    if family == "large7":
        return load_world({**LARGE, "random": {"obstacles": 14, "targets": 8}})
    if family == "polys4":
        return _polys_world(seed)
    raise ValueError(f"unknown family {family!r}; known: {', '.join(FAMILIES)}")


def rates(
    net: Network, robot: Robot, family: str, seeds: Sequence[int], seconds: float = 60.0
) -> NDArray[np.float64]:
    """Per world: gathered and collisions per minute, (len(seeds), 2).

    NaN where a world's objects did not fit.
    """
    return rates_of([net], robot, family, seeds, seconds)[0]


def rates_of(
    nets: Sequence[Network],
    robot: Robot,
    family: str,
    seeds: Sequence[int],
    seconds: float = 60.0,
) -> NDArray[np.float64]:
    """`rates` of every network on the same worlds, (len(nets), len(seeds), 2).

    The networks run together, BATCH of them at a time, each world laid out once: an episode is
    the same whichever others share its batch, so this is `rates` of each, only sooner.
    """
    seeds = list(seeds)
    if family == "polys4":  # laid out once here, not once per network
        worlds = [_polys_world(s).populate(np.random.default_rng(s)) for s in seeds]
    out = np.full((len(nets), len(seeds), 2), math.nan)
    for start in range(0, len(nets), BATCH):
        part = list(nets[start : start + BATCH])
        if family == "polys4":
            each = [net for net in part for _ in seeds]
            episodes = run_batch(
                worlds * len(part), robot, each, seconds, seeds * len(part), record=False
            )
            rows = [{"metrics": e.metrics} for e in episodes]
        else:
            rows = run_seeds(world_of(family, 0), robot, part, seconds, seeds)
        got = [
            (r["metrics"]["gathered_per_minute"], r["metrics"]["collisions_per_minute"])
            if r.get("metrics")
            else (math.nan, math.nan)
            for r in rows
        ]
        out[start : start + len(part)] = np.array(got, dtype=float).reshape(len(part), -1, 2)
    return out
