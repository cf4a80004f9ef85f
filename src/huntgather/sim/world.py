"""Worlds: a validated world file, and the random objects a run's seed adds to it."""

from __future__ import annotations

import contextlib
import dataclasses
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
from huntgather.config.errors import MAPPING_SOURCE
from huntgather.files import by_name
from huntgather.kernels import pcg, placer
from huntgather.sim.geometry import point_segment_distance

#: Radius of the robot's body used to keep random objects clear of the start pose.
START_CLEARANCE_RADIUS = 0.25
MAX_PLACEMENT_TRIES = 2000
_WORD = (1 << 64) - 1


class PlacementError(ValueError):
    """Random objects that cannot be placed: one line naming the world file and the field.

    Attributes:
        problem: What did not fit, e.g. ``"obstacle 38 of 400: could not place a disc ..."``.
        source: The world file as given (``"<mapping>"`` for a world made from a mapping).
        field: The world file's field that asked for it (``"random.obstacles"``), or ``""``.
    """

    def __init__(self, problem: str, source: str = MAPPING_SOURCE, field: str = "") -> None:
        super().__init__(problem, source, field)
        self.problem, self.source, self.field = problem, source, field

    def __str__(self) -> str:
        return ": ".join(part for part in (self.source, self.field, self.problem) if part)

    def at(self, source: str, field: str, what: str) -> PlacementError:
        """This problem, said of `what` (e.g. "obstacle 3 of 5") in a world file's field."""
        return PlacementError(f"{what}: {self.problem}", source, field)


def _which(spec: RandomConfig, obj: int) -> tuple[str, str]:
    """The field and the words for random object obj (obstacles first, then targets)."""
    if obj < spec.obstacles:
        return "random.obstacles", f"obstacle {obj + 1} of {spec.obstacles}"
    return "random.targets", f"target {obj - spec.obstacles + 1} of {spec.targets}"


@dataclass(frozen=True)
class World:
    """A world layout: the arena, its obstacles and targets, and the start pose.

    A world whose config asks for random objects is *abstract*; `populate` places them from a
    generator and returns a concrete world. Everything else reads `config`.

    Attributes:
        config: The validated world file.
        source: The file it came from, as given (for messages; not compared).
    """

    config: WorldConfig
    source: str = dataclasses.field(default=MAPPING_SOURCE, compare=False)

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
            return self.with_discs(random_discs(self.config, rng, self.source))
        return self._with(*_Placer(self.config, rng, self.source).place_all(spec))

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
        return World(cfg, self.source)

    def random_target_position(
        self, rng: np.random.Generator, radius: float, avoid: list[tuple[float, float, float]]
    ) -> tuple[float, float]:
        """A free place for a re-placed target, clear of obstacles and the given discs."""
        placer = _Placer(self.config, rng)
        placer.taken.extend(avoid)
        try:
            x, y = placer.free_disc(radius, self.config.random or RandomConfig())
        except PlacementError as exc:
            raise exc.at(self.source, "on_gather", "re-placing a gathered target") from None
        return x, y


def load_world(source: str | os.PathLike[str] | Mapping[str, Any] | World) -> World:
    """Load and validate a world file (or mapping); the World keeps where it came from."""
    if isinstance(source, World):
        return source
    if isinstance(source, Mapping):
        return World(load_world_config(source))
    found = by_name("worlds", source)  # a path: source is not a mapping here
    label = MAPPING_SOURCE if isinstance(found, Mapping) else os.fspath(found)
    return World(load_world_config(source), label)


def _is_pcg64(rng: object) -> bool:
    return isinstance(rng, np.random.Generator) and isinstance(rng.bit_generator, np.random.PCG64)


def random_discs(
    cfg: WorldConfig, rng: np.random.Generator, source: str = MAPPING_SOURCE
) -> NDArray[np.float64]:
    """Centres and radii (n, 3) of a world's random disc obstacles, then its random targets.

    The compiled placer (kernels.placer) draws from a copy of rng's PCG64 state; rng is then
    left just past the draws the layout used, as the Python placer would leave it.

    Raises:
        PlacementError: as the Python placer would, with the same message (naming source).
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
        raise _too_big(cfg, radius, spec.clearance).at(source, *_which(spec, obj))
    if outcome == placer.NO_ROOM:
        raise PlacementError(_no_room(radius)).at(source, *_which(spec, obj))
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
        f"could not place a disc of radius {radius:.4g} m without overlaps after "
        f"{MAX_PLACEMENT_TRIES} tries; ask for fewer or smaller random objects"
    )


def _too_big(cfg: WorldConfig, radius: float, clearance: float) -> PlacementError:
    return PlacementError(
        f"a disc of radius {radius:.4g} m with clearance {clearance:g} m does not fit in the "
        f"{cfg.arena.width:g} m x {cfg.arena.height:g} m arena"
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

    def __init__(
        self, cfg: WorldConfig, rng: np.random.Generator, source: str = MAPPING_SOURCE
    ) -> None:
        self.cfg = cfg
        self.rng = rng
        self.source = source
        self.taken, self.segments = _fixed(cfg)

    def place_all(self, spec: RandomConfig) -> tuple[list[Any], list[TargetConfig]]:
        """The random obstacles, then targets; a PlacementError names the one that failed."""
        placed: list[Any] = []
        for obj in range(spec.obstacles + spec.targets):
            try:
                placed.append(self.obstacle(spec) if obj < spec.obstacles else self.target(spec))
            except PlacementError as exc:
                raise exc.at(self.source, *_which(spec, obj)) from None
        return placed[: spec.obstacles], placed[spec.obstacles :]

    def free_disc(self, radius: float, spec: RandomConfig) -> tuple[float, float]:
        """A centre for a disc of this radius, clear of everything placed so far."""
        gap = spec.clearance
        w, h = self.cfg.arena.width, self.cfg.arena.height
        margin = radius + gap
        if 2 * margin >= min(w, h):
            raise _too_big(self.cfg, radius, gap)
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
