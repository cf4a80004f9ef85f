"""A batch of concrete worlds as padded arrays (structure of arrays), read by the engine.

Line segments and polygon edges become segments; polygons are also kept whole for the inside
tests. A walled arena's walls are its box (width and height), which the kernels test directly.
Axis 0 is always the world in the batch.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from huntgather.config import (
    DiscObstacle,
    PolygonObstacle,
    SegmentObstacle,
    TargetConfig,
    WorldConfig,
)
from huntgather.kernels import constants as k
from huntgather.kernels.layout import WorldArrays
from huntgather.sim.moving import BOUNCE, STATIC, WAYPOINTS, DiscArrays
from huntgather.sim.world import World

F64 = NDArray[np.float64]
Bool = NDArray[np.bool_]


@dataclass(frozen=True)
class Scene:
    """Padded arrays for B worlds.

    Attributes:
        worlds: the concrete worlds, in batch order.
        width, height: arena sizes, (B,).
        walls: whether each arena has boundary walls, (B,).
        discs: disc obstacles.
        targets: targets (whether a target is still there is engine state, not scene).
        seg: segments (segment obstacles, polygon edges), (B, G, 4) as ax, ay, bx, by.
        seg_on: which segments are real, (B, G).
        poly_x, poly_y: polygon vertices, (B, P, V), counter-clockwise, padded with the first.
        poly_v: which vertices are real, (B, P, V).
        poly_on: which polygons are real, (B, P).
    """

    worlds: tuple[World, ...]
    width: F64
    height: F64
    walls: NDArray[np.bool_]
    discs: DiscArrays
    targets: DiscArrays
    seg: F64
    seg_on: NDArray[np.bool_]
    poly_x: F64
    poly_y: F64
    poly_v: NDArray[np.bool_]
    poly_on: NDArray[np.bool_]

    @cached_property
    def poly_edges(self) -> tuple[F64, F64]:
        """Edge vectors of the polygons, from each vertex to the next, each (B, P, V)."""
        return (
            np.roll(self.poly_x, -1, axis=-1) - self.poly_x,
            np.roll(self.poly_y, -1, axis=-1) - self.poly_y,
        )

    @cached_property
    def arrays(self) -> WorldArrays:
        """Static geometry, object counts and world rules as the compiled kernels take them."""
        b, p, _ = self.poly_x.shape
        ex, ey = self.poly_edges
        poly = np.stack([self.poly_x, self.poly_y, ex, ey], axis=-1)
        poly_c = np.zeros((b, p, 4))
        poly_c[..., 2] = -1.0
        n_vert = self.poly_v.sum(axis=-1)
        for i, j in zip(*np.nonzero(self.poly_on), strict=True):
            n = n_vert[i, j]
            xs, ys = self.poly_x[i, j, :n], self.poly_y[i, j, :n]
            cx, cy = float(xs.mean()), float(ys.mean())
            rad = float(np.max(np.hypot(xs - cx, ys - cy)))
            poly_c[i, j] = cx, cy, rad * (1.0 + 1e-9) + 1e-12, n
        cfgs = [w.config for w in self.worlds]
        wi = np.zeros((b, k.N_WORLD_INTS), dtype=np.int64)
        wi[:, k.W_WALLS] = self.walls
        wi[:, k.W_SEGS] = self.seg_on.sum(axis=1)
        wi[:, k.W_POLYS] = self.poly_on.sum(axis=1)
        wi[:, k.W_DISCS] = self.discs.on.sum(axis=1)
        wi[:, k.W_TARGETS] = self.targets.on.sum(axis=1)
        wi[:, k.W_CELLS_X] = np.ceil(self.width / k.COVERAGE_CELL - k.EPS)
        wi[:, k.W_CELLS_Y] = np.ceil(self.height / k.COVERAGE_CELL - k.EPS)
        wi[:, k.W_END_ON_COLLISION] = [c.end_on_collision for c in cfgs]
        wi[:, k.W_TOUCH] = [c.gather == "touch" for c in cfgs]
        wi[:, k.W_REPLACE] = [c.on_gather == "replace" for c in cfgs]
        wi[:, k.W_DISCS_MOVE] = self.discs.moving
        wi[:, k.W_TARGETS_MOVE] = self.targets.moving
        return WorldArrays(
            wf=np.stack([self.width, self.height], axis=1),
            wi=wi,
            seg=self.seg,
            poly=poly,
            poly_c=poly_c,
        )

    @cached_property
    def coverage_grid(self) -> tuple[int, int]:
        """Coverage cells (nx, ny) that fit the largest arena of the batch."""
        nx = int(np.ceil(np.max(self.width) / k.COVERAGE_CELL - k.EPS))
        ny = int(np.ceil(np.max(self.height) / k.COVERAGE_CELL - k.EPS))
        return nx, ny

    @cached_property
    def starts(self) -> F64:
        """Start poses (x, y, heading), (B, 3)."""
        return np.array([w.start for w in self.worlds], dtype=float).reshape(-1, 3)

    @property
    def size(self) -> int:
        """Number of worlds in the batch."""
        return len(self.worlds)

    @classmethod
    def from_worlds(cls, worlds: Sequence[World]) -> Scene:
        """Stack concrete worlds into one padded scene.

        A world that appears several times (the same object) is packed once and repeated.
        """
        scene, rows = cls.distinct(worlds)
        if scene.size == len(worlds):
            return scene
        return scene._repeat(rows, worlds)

    @classmethod
    def distinct(cls, worlds: Sequence[World]) -> tuple[Scene, NDArray[np.intp]]:
        """The scene of the distinct worlds (objects) among worlds, and the row of each."""
        if not worlds:
            raise ValueError("a scene needs at least one world")
        first: dict[int, int] = {}
        unique: list[World] = []
        for w in worlds:
            if id(w) not in first:
                if not w.concrete:
                    raise ValueError("populate a world's random objects before building a scene")
                first[id(w)] = len(unique)
                unique.append(w)
        if len(unique) == len(worlds):
            return cls._stack(list(worlds)), np.arange(len(worlds))
        return cls._stack(unique), np.array([first[id(w)] for w in worlds])

    @classmethod
    def from_layouts(cls, world: World, placed: F64) -> Scene:
        """The scene of a random-disc world laid out B times, without making the B worlds.

        placed (B, n, 3): each layout's random disc obstacles, then targets, as x, y, radius
        (world.random_discs). The arrays equal those of
        ``from_worlds([world.with_discs(p) for p in placed])``; `worlds` holds the world's
        fixed part (its objects without the random ones) for every layout.
        """
        spec = world.config.random
        if spec is None or spec.polygons:
            raise ValueError("from_layouts takes a world of random discs and targets")
        fixed = world.with_discs(np.zeros((0, 3)))
        b = len(placed)
        base = cls._stack([fixed])._repeat(np.zeros(b, dtype=np.intp), [fixed] * b)
        n_obs = spec.obstacles
        discs = _append_static(base.discs, placed[:, :n_obs])
        targets = _append_static(base.targets, placed[:, n_obs:])
        out = dataclasses.replace(base, discs=discs, targets=targets)
        out.__dict__["starts"] = base.starts
        return out

    def _repeat(self, rows: NDArray[np.intp], worlds: Sequence[World]) -> Scene:
        """The scene whose world i is this scene's world rows[i].

        The kernels' arrays and the start poses are packed for the distinct worlds only and
        repeated too, which keeps large batches of a few layouts quick to set up.
        """
        fields = {
            f.name: getattr(self, f.name)[rows]
            for f in dataclasses.fields(self)
            if f.name not in ("worlds", "discs", "targets")
        }
        discs, targets = (
            DiscArrays(*(getattr(d, f.name)[rows] for f in dataclasses.fields(d)))
            for d in (self.discs, self.targets)
        )
        out = Scene(worlds=tuple(worlds), discs=discs, targets=targets, **fields)
        # cached_property stores in the instance dict, which a frozen dataclass allows.
        out.__dict__["arrays"] = WorldArrays._make(a[rows] for a in self.arrays)
        out.__dict__["starts"] = self.starts[rows]
        return out

    @classmethod
    def _stack(cls, worlds: list[World]) -> Scene:
        cfgs = [w.config for w in worlds]
        discs = [[o for o in c.obstacles if isinstance(o, DiscObstacle)] for c in cfgs]
        polys = [[o for o in c.obstacles if isinstance(o, PolygonObstacle)] for c in cfgs]
        segs = [_segments(c, p) for c, p in zip(cfgs, polys, strict=True)]
        n_seg = max(1, max(len(s) for s in segs))
        seg = np.zeros((len(cfgs), n_seg, 4))
        seg[..., 2] = 1.0  # padding: a harmless unit segment, masked off
        seg_on = np.zeros((len(cfgs), n_seg), dtype=bool)
        for b, ss in enumerate(segs):
            if ss:
                seg[b, : len(ss)] = ss
                seg_on[b, : len(ss)] = True
        px, py, pv, pon = _polygon_arrays(polys)
        return cls(
            worlds=tuple(worlds),
            width=np.array([c.arena.width for c in cfgs], dtype=float),
            height=np.array([c.arena.height for c in cfgs], dtype=float),
            walls=np.array([c.walls for c in cfgs], dtype=bool),
            discs=disc_arrays(discs),
            targets=disc_arrays([list(c.targets) for c in cfgs]),
            seg=seg,
            seg_on=seg_on,
            poly_x=px,
            poly_y=py,
            poly_v=pv,
            poly_on=pon,
        )


def _segments(
    cfg: WorldConfig, polys: list[PolygonObstacle]
) -> list[tuple[float, float, float, float]]:
    out: list[tuple[float, float, float, float]] = []
    out += [(*o.start, *o.end) for o in cfg.obstacles if isinstance(o, SegmentObstacle)]
    for p in polys:
        pts = p.points
        out += [(*pts[i], *pts[(i + 1) % len(pts)]) for i in range(len(pts))]
    return out


def _polygon_arrays(polys: list[list[PolygonObstacle]]) -> tuple[F64, F64, Bool, Bool]:
    n_poly = max(1, max(len(p) for p in polys))
    n_vert = max([3] + [len(o.points) for p in polys for o in p])
    shape = (len(polys), n_poly, n_vert)
    px, py = np.zeros(shape), np.zeros(shape)
    pv = np.zeros(shape, dtype=bool)
    pon = np.zeros(shape[:2], dtype=bool)
    for b, ps in enumerate(polys):
        for i, o in enumerate(ps):
            pts = np.array(o.points, dtype=float)
            padded = np.vstack([pts, np.repeat(pts[:1], n_vert - len(pts), axis=0)])
            px[b, i], py[b, i] = padded[:, 0], padded[:, 1]
            pv[b, i, : len(pts)] = True
            pon[b, i] = True
    return px, py, pv, pon


def _append_static(d: DiscArrays, placed: F64) -> DiscArrays:
    """Discs d (the same in every world) followed by static discs placed (B, n, 3) per world.

    Padded as disc_arrays pads them.
    """
    b, n = placed.shape[:2]
    real = int(d.on[0].sum())
    total = max(1, real + n)

    def grow(a: np.ndarray, fill: float) -> np.ndarray:
        out = np.full((b, total, *a.shape[2:]), fill, dtype=a.dtype)
        out[:, :real] = a[:, :real]
        return out

    x0, y0, r, on = grow(d.x0, 0.0), grow(d.y0, 0.0), grow(d.r, 1.0), grow(d.on, False)
    x0[:, real : real + n], y0[:, real : real + n] = placed[..., 0], placed[..., 1]
    r[:, real : real + n], on[:, real : real + n] = placed[..., 2], True
    wp = grow(d.wp, 0.0)
    wp[:, real : real + n] = np.stack([x0, y0], axis=-1)[:, real : real + n, None, :]
    return DiscArrays(
        x0, y0, r, on, grow(d.kind, STATIC), grow(d.vx, 0.0), grow(d.vy, 0.0), wp,
        grow(d.wp_cum, 0.0), grow(d.speed, 0.0),
    )  # fmt: skip


def disc_arrays(per_world: Sequence[Sequence[DiscObstacle | TargetConfig]]) -> DiscArrays:
    """Pad lists of disc-like configs (x, y, radius, velocity, waypoints, speed) to arrays."""
    b = len(per_world)
    n = max(1, max(len(d) for d in per_world))
    k = max([1] + [len(o.waypoints) + 1 for d in per_world for o in d if o.waypoints])
    x0, y0, r = np.zeros((b, n)), np.zeros((b, n)), np.ones((b, n))
    vx, vy, speed = np.zeros((b, n)), np.zeros((b, n)), np.zeros((b, n))
    on = np.zeros((b, n), dtype=bool)
    kind = np.full((b, n), STATIC, dtype=np.int8)
    wp = np.zeros((b, n, k, 2))
    cum = np.zeros((b, n, k + 1))
    where = [(i, j, o) for i, discs in enumerate(per_world) for j, o in enumerate(discs)]
    if where:
        ii = np.array([i for i, _, _ in where])
        jj = np.array([j for _, j, _ in where])
        x0[ii, jj] = [o.x for _, _, o in where]
        y0[ii, jj] = [o.y for _, _, o in where]
        r[ii, jj] = [o.radius for _, _, o in where]
        on[ii, jj] = True
        wp[ii, jj] = np.stack([x0[ii, jj], y0[ii, jj]], axis=-1)[:, None, :]
    for i, j, o in where:
        if o.velocity is not None:
            kind[i, j] = BOUNCE
            vx[i, j], vy[i, j] = o.velocity
        elif o.waypoints:
            kind[i, j] = WAYPOINTS
            loop = [(o.x, o.y), *o.waypoints]
            loop += [loop[0]] * (k - len(loop))
            wp[i, j] = loop
            legs = [math.dist(loop[m], loop[(m + 1) % k]) for m in range(k)]
            cum[i, j, 1:] = np.cumsum(legs)
            speed[i, j] = o.speed
    return DiscArrays(x0, y0, r, on, kind, vx, vy, wp, cum, speed)
