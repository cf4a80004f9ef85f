"""Worlds: a validated world file, and the random objects a run's seed adds to it."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from huntgather.config import (
    DiscObstacle,
    PolygonObstacle,
    RandomConfig,
    SegmentObstacle,
    TargetConfig,
    WorldConfig,
    load_world_config,
)
from huntgather.geometry import point_segment_distance
from huntgather.kernels import placer

#: Radius of the robot's body used to keep random objects clear of the start pose.
START_CLEARANCE_RADIUS = 0.25
MAX_PLACEMENT_TRIES = 2000
#: Draws handed to the compiled placer at first (a layout of 16 objects takes about 400).
_FIRST_DRAWS = 2048
#: Draws per seed for many layouts at once (most need fewer; the rest get more one by one).
_BATCH_DRAWS = 1024


class PlacementError(ValueError):
    """Raised when random objects cannot be placed without overlaps."""


@dataclass(frozen=True)
class World:
    """A world layout: the arena, its obstacles and targets, and the start pose.

    A world whose config asks for random objects is *abstract*; `populate` places them from a
    generator and returns a concrete world. Everything else reads `config`.
    """

    config: WorldConfig

    @property
    def width(self) -> float:
        """Arena width in metres."""
        return self.config.arena.width

    @property
    def height(self) -> float:
        """Arena height in metres."""
        return self.config.arena.height

    @property
    def start(self) -> tuple[float, float, float]:
        """Start pose (x, y, heading in radians)."""
        return self.config.start.pose

    @property
    def concrete(self) -> bool:
        """Whether no random objects remain to be placed."""
        r = self.config.random
        return r is None or (r.obstacles == 0 and r.targets == 0)

    def populate(self, rng: np.random.Generator) -> World:
        """Place the random objects this world asks for, drawing from rng.

        Disc obstacles and targets are placed by the compiled placer (`random_discs`), which
        gives the Python placer's layouts; random polygons by the Python placer.
        """
        if self.concrete:
            return self
        spec = self.config.random
        assert spec is not None
        if not spec.polygons and isinstance(rng, np.random.Generator):
            return self.with_discs(random_discs(self.config, rng))
        sampler = _Placer(self.config, rng)
        obstacles = [sampler.obstacle(spec) for _ in range(spec.obstacles)]
        targets = [sampler.target(spec) for _ in range(spec.targets)]
        return self._with(obstacles, targets)

    def with_discs(self, placed: NDArray[np.float64]) -> World:
        """This world with its random disc obstacles, then targets, at placed (n, 3): x, y, r."""
        spec = self.config.random
        assert spec is not None
        rows = placed.tolist()
        obstacles = [DiscObstacle(shape="disc", x=x, y=y, radius=r) for x, y, r in rows]
        targets = [TargetConfig(x=x, y=y, radius=r) for x, y, r in rows[spec.obstacles :]]
        return self._with(obstacles[: spec.obstacles], targets)

    def _with(self, obstacles: list, targets: list[TargetConfig]) -> World:
        """This world with random objects added after its fixed ones."""
        cfg = self.config.model_copy(
            update={
                "obstacles": [*self.config.obstacles, *obstacles],
                "targets": [*self.config.targets, *targets],
                "random": None,
            }
        )
        return World(cfg)

    def random_target_position(
        self, rng: np.random.Generator, radius: float, avoid: list[tuple[float, float, float]]
    ) -> tuple[float, float]:
        """A free place for a re-placed target, clear of obstacles and the given discs."""
        placer = _Placer(self.config, rng)
        placer.taken.extend(avoid)
        x, y = placer.free_disc(radius, self.config.random or RandomConfig())
        return x, y


def load_world(source: str | os.PathLike[str] | Mapping[str, Any] | World) -> World:
    """Load and validate a world file (or mapping)."""
    if isinstance(source, World):
        return source
    return World(load_world_config(source))


def random_discs(cfg: WorldConfig, rng: np.random.Generator) -> NDArray[np.float64]:
    """Centres and radii (n, 3) of a world's random disc obstacles, then its random targets.

    The compiled placer (kernels.placer) works on draws made beforehand; rng is then left just
    past the draws the layout used, as the Python placer would leave it.

    Raises:
        PlacementError: as the Python placer would, with the same message.
    """
    spec = cfg.random
    assert spec is not None
    out = np.zeros((spec.obstacles + spec.targets, 3))
    state = rng.bit_generator.state
    outcome, used, obj = _place(cfg, rng, rng.random(_FIRST_DRAWS), out)
    rng.bit_generator.state = state
    rng.random(used)
    radius = float(out[obj, 2]) if obj >= 0 else 0.0
    if outcome == placer.TOO_BIG:
        raise PlacementError(f"a disc of radius {radius} m does not fit in the arena")
    if outcome == placer.NO_ROOM:
        raise PlacementError(_no_room(radius))
    return out


def random_discs_of_seeds(cfg: WorldConfig, seeds: list[int]) -> tuple[NDArray, NDArray]:
    """`random_discs` for the generators default_rng(seed) of many seeds, at once.

    Returns the layouts (B, n, 3) and whether each seed's fits (B,); a seed's layout is the one
    World.populate(np.random.default_rng(seed)) makes. The generators are thrown away after,
    so their draws need not be rewound.
    """
    spec = cfg.random
    assert spec is not None
    if not seeds:
        return np.zeros((0, spec.obstacles + spec.targets, 3)), np.zeros(0, dtype=bool)
    rngs = [np.random.default_rng(s) for s in seeds]
    draws = np.stack([g.random(_BATCH_DRAWS) for g in rngs]).reshape(len(seeds), _BATCH_DRAWS)
    out = np.zeros((len(seeds), spec.obstacles + spec.targets, 3))
    result = np.zeros((len(seeds), 3), dtype=np.int64)
    fixed, segs, args = _placer_args(cfg, rngs[0])
    placer.place(draws, *args[:2], fixed, segs, *args[2:], out, result)
    outcome = result[:, 0]
    for b in np.flatnonzero(outcome == placer.MORE_DRAWS).tolist():
        more = np.concatenate([draws[b], rngs[b].random(_FIRST_DRAWS)])
        outcome[b] = _place(cfg, rngs[b], more, out[b])[0]
    return out, outcome == placer.PLACED


def _placer_args(cfg: WorldConfig, rng: np.random.Generator) -> tuple[NDArray, NDArray, tuple]:
    """The fixed discs, segments and the scalar arguments of the compiled placer."""
    spec = cfg.random
    assert spec is not None
    base = _Placer(cfg, rng)  # for what it takes from cfg; it draws nothing
    fixed = np.array(base.taken, dtype=float).reshape(-1, 3)
    segs = np.array(base.segments, dtype=float).reshape(-1, 4)
    lo, hi = spec.obstacle_radius
    args = (float(cfg.arena.width), float(cfg.arena.height), spec.obstacles, float(lo))
    args += (float(hi), spec.targets, float(spec.target_radius), float(spec.clearance))
    return fixed, segs, (*args, MAX_PLACEMENT_TRIES)


def _place(
    cfg: WorldConfig, rng: np.random.Generator, draws: NDArray, out: NDArray
) -> tuple[int, int, int]:
    """Run the compiled placer, drawing more from rng as long as it asks for more."""
    fixed, segs, args = _placer_args(cfg, rng)
    result = np.zeros((1, 3), dtype=np.int64)
    while True:
        placer.place(draws[None], *args[:2], fixed, segs, *args[2:], out[None], result)
        outcome, used, obj = result[0].tolist()
        if outcome != placer.MORE_DRAWS:
            return outcome, used, obj
        draws = np.concatenate([draws, rng.random(draws.size)])


def _no_room(radius: float) -> str:
    return (
        f"could not place a disc of radius {radius} m without overlaps after "
        f"{MAX_PLACEMENT_TRIES} tries; ask for fewer or smaller random objects"
    )


class _Placer:
    """Rejection sampling of discs that overlap nothing already in the world."""

    def __init__(self, cfg: WorldConfig, rng: np.random.Generator) -> None:
        self.cfg = cfg
        self.rng = rng
        sx, sy, _ = cfg.start.pose
        self.taken: list[tuple[float, float, float]] = [(sx, sy, START_CLEARANCE_RADIUS)]
        self.segments: list[tuple[float, float, float, float]] = []
        for ob in cfg.obstacles:
            if isinstance(ob, DiscObstacle):
                self.taken.append((ob.x, ob.y, ob.radius))
            elif isinstance(ob, SegmentObstacle):
                self.segments.append((*ob.start, *ob.end))
            elif isinstance(ob, PolygonObstacle):
                pts = ob.points
                cx = sum(p[0] for p in pts) / len(pts)
                cy = sum(p[1] for p in pts) / len(pts)
                self.taken.append((cx, cy, max(math.dist((cx, cy), p) for p in pts)))
        self.taken.extend((t.x, t.y, t.radius) for t in cfg.targets)

    def free_disc(self, radius: float, spec: RandomConfig) -> tuple[float, float]:
        """A centre for a disc of this radius, clear of everything placed so far."""
        gap = spec.clearance
        w, h = self.cfg.arena.width, self.cfg.arena.height
        margin = radius + gap
        if 2 * margin >= min(w, h):
            raise PlacementError(f"a disc of radius {radius} m does not fit in the arena")
        for _ in range(MAX_PLACEMENT_TRIES):
            x = float(self.rng.uniform(margin, w - margin))
            y = float(self.rng.uniform(margin, h - margin))
            clear_of_discs = all(
                math.dist((x, y), (tx, ty)) >= tr + radius + gap for tx, ty, tr in self.taken
            )
            if clear_of_discs and all(
                point_segment_distance(x, y, *seg) >= radius + gap for seg in self.segments
            ):
                self.taken.append((x, y, radius))
                return x, y
        raise PlacementError(_no_room(radius))

    def obstacle(self, spec: RandomConfig) -> DiscObstacle | PolygonObstacle:
        """One random obstacle: a disc, or (if asked for) sometimes a convex polygon."""
        lo, hi = spec.obstacle_radius
        radius = float(self.rng.uniform(lo, hi))
        polygon = spec.polygons and self.rng.random() < 1.0 / 3.0
        x, y = self.free_disc(radius, spec)
        if not polygon:
            return DiscObstacle(shape="disc", x=x, y=y, radius=radius)
        n = int(self.rng.integers(3, 7))
        # Points on a circle in angular order always make a convex polygon.
        base = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
        jitter = self.rng.uniform(-0.3, 0.3, n) * (2.0 * np.pi / n)
        angles = base + jitter + self.rng.uniform(0.0, 2.0 * np.pi)
        pts = [(x + radius * math.cos(a), y + radius * math.sin(a)) for a in angles]
        return PolygonObstacle(shape="polygon", points=pts)

    def target(self, spec: RandomConfig) -> TargetConfig:
        """One random static target."""
        x, y = self.free_disc(spec.target_radius, spec)
        return TargetConfig(x=x, y=y, radius=spec.target_radius)
