"""Worlds: a validated world file, and the random objects a run's seed adds to it."""

from __future__ import annotations

import contextlib
import math
import os
from collections.abc import Mapping, Sequence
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
from huntgather.kernels import pcg, placer
from huntgather.sim.geometry import point_segment_distance

#: Radius of the robot's body used to keep random objects clear of the start pose.
START_CLEARANCE_RADIUS = 0.25
MAX_PLACEMENT_TRIES = 2000
_WORD = (1 << 64) - 1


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

        Disc obstacles and targets from a PCG64 generator (numpy's default) are placed by the
        compiled placer (`random_discs`), which gives the Python placer's layouts; random
        polygons, and other generators, by the Python placer.
        """
        if self.concrete:
            return self
        spec = self.config.random
        assert spec is not None
        if not spec.polygons and _is_pcg64(rng):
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

    def _with(
        self, obstacles: Sequence[DiscObstacle | PolygonObstacle], targets: list[TargetConfig]
    ) -> World:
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


def _is_pcg64(rng: object) -> bool:
    return isinstance(rng, np.random.Generator) and isinstance(rng.bit_generator, np.random.PCG64)


def random_discs(cfg: WorldConfig, rng: np.random.Generator) -> NDArray[np.float64]:
    """Centres and radii (n, 3) of a world's random disc obstacles, then its random targets.

    The compiled placer (kernels.placer) draws from a copy of rng's PCG64 state; rng is then
    left just past the draws the layout used, as the Python placer would leave it.

    Raises:
        PlacementError: as the Python placer would, with the same message.
    """
    spec = cfg.random
    assert spec is not None
    state = rng.bit_generator.state
    words = state["state"]["state"], state["state"]["inc"]
    gens = np.array([[w >> 64, w & _WORD] for w in words], dtype=np.uint64).reshape(1, 4)
    out = np.zeros((1, spec.obstacles + spec.targets, 3))
    outcome, obj = _place(cfg, gens, out)[0].tolist()
    state["state"]["state"] = (int(gens[0, 0]) << 64) | int(gens[0, 1])
    rng.bit_generator.state = state
    radius = float(out[0, obj, 2]) if obj >= 0 else 0.0
    if outcome == placer.TOO_BIG:
        raise PlacementError(f"a disc of radius {radius} m does not fit in the arena")
    if outcome == placer.NO_ROOM:
        raise PlacementError(_no_room(radius))
    layout: NDArray[np.float64] = out[0]
    return layout


def random_discs_of_seeds(
    cfg: WorldConfig, seeds: list[int]
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """`random_discs` for the generators default_rng(seed) of many seeds, at once.

    Returns the layouts (B, n, 3) and whether each seed's fits (B,); a seed's layout is the one
    World.populate(np.random.default_rng(seed)) makes. The compiled placer seeds the generators
    itself (kernels.pcg) for seeds below 2**64, and lays out the arenas in parallel.
    """
    spec = cfg.random
    assert spec is not None
    out = np.zeros((len(seeds), spec.obstacles + spec.targets, 3))
    gens = np.zeros((len(seeds), 4), dtype=np.uint64)
    if all(0 <= s <= _WORD for s in seeds):
        pcg.seed_generators(np.array(seeds, dtype=np.uint64).reshape(-1), gens)
        return out, _place(cfg, gens, out)[:, 0] == placer.PLACED
    fits = np.zeros(len(seeds), dtype=bool)
    for b, seed in enumerate(seeds):  # numpy refuses negative seeds with its own message
        with contextlib.suppress(PlacementError):
            out[b] = random_discs(cfg, np.random.default_rng(seed))
            fits[b] = True
    return out, fits


def _place(
    cfg: WorldConfig, gens: NDArray[np.uint64], out: NDArray[np.float64]
) -> NDArray[np.int64]:
    """Run the compiled placer on generators gens (B, 4) into out; its results (B, 2)."""
    spec = cfg.random
    assert spec is not None
    taken, segments = _fixed(cfg)
    fixed = np.array(taken, dtype=float).reshape(-1, 3)
    segs = np.array(segments, dtype=float).reshape(-1, 4)
    lo, hi = spec.obstacle_radius
    width, height = float(cfg.arena.width), float(cfg.arena.height)
    result = np.zeros((len(gens), 2), dtype=np.int64)
    placer.place(
        gens, width, height, fixed, segs, spec.obstacles, float(lo), float(hi), spec.targets,
        float(spec.target_radius), float(spec.clearance), MAX_PLACEMENT_TRIES, out, result,
    )  # fmt: skip
    return result


def _no_room(radius: float) -> str:
    return (
        f"could not place a disc of radius {radius} m without overlaps after "
        f"{MAX_PLACEMENT_TRIES} tries; ask for fewer or smaller random objects"
    )


def _fixed(cfg: WorldConfig) -> tuple[list[tuple[float, ...]], list[tuple[float, ...]]]:
    """What random objects must keep clear of: discs around fixed things, and segment obstacles.

    The discs (x, y, radius) are around the start, the fixed discs, polygons and targets; the
    segment obstacles are (ax, ay, bx, by).
    """
    sx, sy, _ = cfg.start.pose
    taken: list[tuple[float, ...]] = [(sx, sy, START_CLEARANCE_RADIUS)]
    segments: list[tuple[float, ...]] = []
    for ob in cfg.obstacles:
        if isinstance(ob, DiscObstacle):
            taken.append((ob.x, ob.y, ob.radius))
        elif isinstance(ob, SegmentObstacle):
            segments.append((*ob.start, *ob.end))
        elif isinstance(ob, PolygonObstacle):
            pts = ob.points
            cx = sum(p[0] for p in pts) / len(pts)
            cy = sum(p[1] for p in pts) / len(pts)
            taken.append((cx, cy, max(math.dist((cx, cy), p) for p in pts)))
    taken.extend((t.x, t.y, t.radius) for t in cfg.targets)
    return taken, segments


class _Placer:
    """Rejection sampling of discs that overlap nothing already in the world."""

    def __init__(self, cfg: WorldConfig, rng: np.random.Generator) -> None:
        self.cfg = cfg
        self.rng = rng
        self.taken, self.segments = _fixed(cfg)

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
