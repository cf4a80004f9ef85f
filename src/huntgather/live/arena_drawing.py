"""Drawing the live window's arena: the world, the path, the sensors' beams and the robot.

The arena has two views. "map" shows the whole world. "robot", the robot's-eye view, fogs the
map everywhere but inside the sensors' sectors, so a person teaching sees what the robot can
sense and no more: a person who steers by things the sensors cannot see teaches the network
to act on nothing it has.

A mixin of the Renderer (`huntgather.live.render`), as the panel is (`huntgather.live.panel`):
it lays the world out on the renderer's surface (metres to pixels) and draws onto it, and
without a world (a real robot: no map) lays the robot out at the arena's centre.
"""

from __future__ import annotations

import math

import numpy as np
import pygame
from numpy.typing import NDArray

from huntgather.config import DiscObstacle, PolygonObstacle, SegmentObstacle, WorldConfig
from huntgather.live.palette import (
    ARENA_WIDTH,
    BACKGROUND,
    BEAM_ALPHA,
    FLOOR,
    FOG_SHADE,
    HEADING_COLOUR,
    MARGIN,
    MAX_PATH_POINTS,
    NETWORK_PATH,
    OBSTACLE_BEAM,
    OBSTACLE_COLOUR,
    OPEN_EDGE,
    PANEL,
    PATH_COLOUR,
    ROBOT_COLOUR,
    ROBOT_EDGE,
    TARGET_BEAM,
    TARGET_COLOUR,
    TARGET_EDGE,
    WALL_COLOUR,
)
from huntgather.sim.robot import OBSTACLE, TARGET, Robot
from huntgather.sim.world import World

#: Points on each sector's arc.
ARC_POINTS = 13


class ArenaDrawing:
    """Drawing of the arena; needs `surface`, `size` and `robot`.

    `_layout` (a world) or `_layout_robot` (no map) sets the scale, the origin and the
    background that never moves.
    """

    surface: pygame.Surface
    size: tuple[int, int]
    robot: Robot
    _fog: pygame.Surface | None
    _fog_grey: pygame.Surface | None
    _world_cfg: WorldConfig | None

    # --- geometry -----------------------------------------------------------------------------

    def _layout(self, world: World) -> None:
        self._world_cfg = world.config
        w, h = world.width, world.height
        avail_w = min(ARENA_WIDTH, self.size[0]) - 2 * MARGIN
        avail_h = self.size[1] - 2 * MARGIN
        self.scale = min(avail_w / w, avail_h / h)
        self.origin = (
            MARGIN + 0.5 * (avail_w - w * self.scale),
            MARGIN + 0.5 * (avail_h - h * self.scale) + h * self.scale,
        )
        self._background = self._draw_background(world)

    def _layout_robot(self) -> None:
        """No map (a real robot): the robot at the arena's centre, its longest beam in view."""
        self._world_cfg = None
        robot = self.robot
        reach = float(np.max(robot.range + np.hypot(robot.mount[:, 0], robot.mount[:, 1])))
        reach = max(reach, float(robot.config.body_radius), 1e-3)
        avail_w = min(ARENA_WIDTH, self.size[0]) - 2 * MARGIN
        avail_h = self.size[1] - 2 * MARGIN
        self.scale = 0.9 * min(avail_w, avail_h) / (2 * reach)
        self.origin = (MARGIN + 0.5 * avail_w, MARGIN + 0.5 * avail_h)
        bg = pygame.Surface(self.size)
        bg.fill(BACKGROUND)
        pygame.draw.rect(bg, PANEL, (ARENA_WIDTH, 0, self.size[0] - ARENA_WIDTH, self.size[1]))
        self._background = bg

    def world_to_px(self, x: float, y: float) -> tuple[int, int]:
        """The pixel showing world point (x, y) in metres (y up on screen)."""
        return (
            round(self.origin[0] + x * self.scale),
            round(self.origin[1] - y * self.scale),
        )

    def _px(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.int64]:
        """Vectorised world_to_px: points (N, 2) in pixels."""
        return np.stack(
            [
                np.rint(self.origin[0] + np.asarray(x) * self.scale),
                np.rint(self.origin[1] - np.asarray(y) * self.scale),
            ],
            axis=-1,
        ).astype(int)

    def _len(self, metres: float) -> int:
        return max(1, round(metres * self.scale))

    # --- the arena ----------------------------------------------------------------------------

    def _draw_background(self, world: World) -> pygame.Surface:
        """Everything that never moves: the floor, walls, segments, polygons, static discs."""
        bg = pygame.Surface(self.size)
        bg.fill(BACKGROUND)
        pygame.draw.rect(bg, PANEL, (ARENA_WIDTH, 0, self.size[0] - ARENA_WIDTH, self.size[1]))
        cfg = world.config
        x0, y1 = self.world_to_px(0.0, 0.0)
        x1, y0 = self.world_to_px(cfg.arena.width, cfg.arena.height)
        floor = pygame.Rect(x0, y0, x1 - x0, y1 - y0)
        pygame.draw.rect(bg, FLOOR, floor)
        if cfg.walls:
            pygame.draw.rect(bg, WALL_COLOUR, floor.inflate(4, 4), 3)
        else:
            pygame.draw.rect(bg, OPEN_EDGE, floor, 1)
        for ob in cfg.obstacles:
            if isinstance(ob, SegmentObstacle):
                pygame.draw.line(
                    bg, OBSTACLE_COLOUR, self.world_to_px(*ob.start), self.world_to_px(*ob.end), 4
                )
            elif isinstance(ob, PolygonObstacle):
                pygame.draw.polygon(bg, OBSTACLE_COLOUR, [self.world_to_px(*p) for p in ob.points])
            elif isinstance(ob, DiscObstacle) and not ob.dynamic:
                pygame.draw.circle(
                    bg, OBSTACLE_COLOUR, self.world_to_px(ob.x, ob.y), self._len(ob.radius)
                )
        return bg

    def _draw_moving_discs(self, sim) -> None:
        """Dynamic disc obstacles where they are now, and the present targets."""
        scene, t = sim.scene, sim.time
        if scene.discs.dynamic:
            dx, dy = scene.discs.positions(t, scene.width, scene.height)
            moving = scene.discs.on[0] & (scene.discs.kind[0] != 0)
            for j in np.flatnonzero(moving):
                centre = self.world_to_px(float(dx[0, j]), float(dy[0, j]))
                pygame.draw.circle(
                    self.surface, OBSTACLE_COLOUR, centre, self._len(scene.discs.r[0, j])
                )
        tx, ty = sim.targets.positions(t, scene.width, scene.height)
        for j in np.flatnonzero(sim.present[0]):
            centre = self.world_to_px(float(tx[0, j]), float(ty[0, j]))
            r = max(3, self._len(sim.targets.r[0, j]))
            pygame.draw.circle(self.surface, TARGET_COLOUR, centre, r)
            pygame.draw.circle(self.surface, TARGET_EDGE, centre, r, 1)

    def balls_in_view(self, sim, pose: NDArray[np.float64]) -> NDArray[np.int64]:
        """The present targets that any target sensor's sector touches (within its range).

        A ball is small: in the robot's-eye view one that a sector touches is drawn whole over
        the fog, not cut to the sector, so a person sees a ball, not a sliver. Tested on its
        centre and eight points of its rim.
        """
        robot = self.robot
        tx, ty = sim.targets.positions(sim.time, sim.scene.width, sim.scene.height)
        ids = np.flatnonzero(sim.present[0])
        if not len(ids):
            return ids
        x, y, th = (float(v) for v in pose)
        c, s = math.cos(th), math.sin(th)
        rim = np.linspace(0.0, 2.0 * math.pi, 8, endpoint=False)
        r = np.asarray(sim.targets.r, dtype=float)[0, ids, None]
        px = np.asarray(tx, dtype=float)[0, ids, None] + np.concatenate(
            [np.zeros((len(ids), 1)), r * np.cos(rim)], axis=1
        )
        py = np.asarray(ty, dtype=float)[0, ids, None] + np.concatenate(
            [np.zeros((len(ids), 1)), r * np.sin(rim)], axis=1
        )
        seen = np.zeros(len(ids), bool)
        for k in np.flatnonzero(robot.kind == TARGET):
            mx, my = robot.mount[k]
            dx, dy = px - (x + c * mx - s * my), py - (y + s * mx + c * my)
            off = np.angle(np.exp(1j * (np.arctan2(dy, dx) - th - robot.direction[k])))
            inside = (np.hypot(dx, dy) <= robot.range[k]) & (np.abs(off) <= robot.half_beam[k])
            seen |= inside.any(axis=1)
        return ids[seen]

    def _draw_balls_in_view(self, sim, pose: NDArray[np.float64]) -> None:
        """Over the fog: every ball a target sector touches, whole (`balls_in_view`)."""
        tx, ty = sim.targets.positions(sim.time, sim.scene.width, sim.scene.height)
        for j in self.balls_in_view(sim, pose):
            centre = self.world_to_px(float(tx[0, j]), float(ty[0, j]))
            r = max(3, self._len(sim.targets.r[0, j]))
            pygame.draw.circle(self.surface, TARGET_COLOUR, centre, r)
            pygame.draw.circle(self.surface, TARGET_EDGE, centre, r, 1)

    def _draw_path(self, path: NDArray[np.float64], drivers=None) -> None:
        """The path so far, thinned to MAX_PATH_POINTS.

        Where the network drove (drivers True) it is drawn in its own colour.
        """
        if len(path) < 2:
            return
        step = max(1, math.ceil(len(path) / MAX_PATH_POINTS))
        index = np.arange(0, len(path), step)
        if index[-1] != len(path) - 1:
            index = np.append(index, len(path) - 1)
        pts = self._px(path[index, 0], path[index, 1])
        net = None
        if drivers is not None and len(drivers) == len(path):
            net = np.asarray(drivers, dtype=bool)[index]
        if net is None or not net.any():
            # pygame takes any sequence of points, an array too; its stubs ask for a Sequence.
            pygame.draw.lines(self.surface, PATH_COLOUR, False, pts, 2)  # type: ignore[arg-type]
            return
        # runs of one driver, each drawn in its colour (a run shares its first point)
        cuts = np.flatnonzero(net[1:] != net[:-1]) + 1
        for lo, hi in zip([0, *cuts], [*cuts, len(pts)], strict=True):
            seg = pts[max(lo - 1, 0) : hi]
            if len(seg) >= 2:
                colour = NETWORK_PATH if net[lo] else PATH_COLOUR
                pygame.draw.lines(self.surface, colour, False, seg, 2)  # type: ignore[arg-type]

    def _sectors(self, pose: NDArray[np.float64]) -> list[NDArray[np.int64]]:
        """Each sensor's sector in pixels: its mount point, then ARC_POINTS along its range."""
        robot = self.robot
        x, y, th = (float(v) for v in pose)
        c, s = math.cos(th), math.sin(th)
        out = []
        for k in range(robot.n_sensors):
            mx, my = robot.mount[k]
            px, py = x + c * mx - s * my, y + s * mx + c * my
            axis = th + robot.direction[k]
            arc = np.linspace(axis - robot.half_beam[k], axis + robot.half_beam[k], ARC_POINTS)
            rng = robot.range[k]
            out.append(
                self._px(
                    np.concatenate([[px], px + rng * np.cos(arc)]),
                    np.concatenate([[py], py + rng * np.sin(arc)]),
                )
            )
        return out

    def _draw_fog(self, pose: NDArray[np.float64]) -> None:
        """The robot's-eye view: hide the arena but for the sensors' sectors.

        Outside the sectors the frame becomes one flat grey (FOG_SHADE), so that nothing the
        sensors cannot see shows through: a mask (black, the sectors white) multiplied onto the
        frame, then the grey (the sectors black) taken where it is brighter. Two opaque blits a
        frame, the fastest of pygame's ways (per-pixel alpha takes twice as long).
        """
        size = (min(ARENA_WIDTH, self.size[0]), self.size[1])
        mask, grey = self._fog, self._fog_grey
        if mask is None or grey is None or mask.get_size() != size:
            mask, grey = pygame.Surface(size), pygame.Surface(size)
            self._fog, self._fog_grey = mask, grey
        sectors = [[tuple(p) for p in pts] for pts in self._sectors(pose)]
        mask.fill((0, 0, 0))
        grey.fill((FOG_SHADE,) * 3)
        for pts in sectors:
            pygame.draw.polygon(mask, (255, 255, 255), pts)
            pygame.draw.polygon(grey, (0, 0, 0), pts)
        self.surface.blit(mask, (0, 0), special_flags=pygame.BLEND_MULT)
        self.surface.blit(grey, (0, 0), special_flags=pygame.BLEND_MAX)

    def _draw_beams(self, pose: NDArray[np.float64], readings: NDArray[np.float64]) -> None:
        """Each sensor's sector, shaded by its reading.

        An obstacle beam is a blue wedge from faint (reading 0) to strong (1); a target beam a green
        outline, filled green as strongly as it reads (obstacle and target sensors often share a
        sector, so the two stay apart).
        """
        robot = self.robot
        lo_alpha, hi_alpha = BEAM_ALPHA
        for k, pts in enumerate(self._sectors(pose)):
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            box = pygame.Surface((int(hi[0] - lo[0]) + 3, int(hi[1] - lo[1]) + 3), pygame.SRCALPHA)
            reading = float(readings[k]) if k < len(readings) else 0.0
            reading = float(np.clip(reading, 0.0, 1.0)) if np.isfinite(reading) else 0.0
            local = [tuple(p) for p in pts - lo + 1]
            if robot.kind[k] == OBSTACLE:
                alpha = round(lo_alpha + (hi_alpha - lo_alpha) * reading)
                pygame.draw.polygon(box, (*OBSTACLE_BEAM, alpha), local)
                pygame.draw.polygon(box, (*OBSTACLE_BEAM, 120), local, 1)
            else:
                if reading > 0:
                    pygame.draw.polygon(box, (*TARGET_BEAM, round(hi_alpha * reading)), local)
                pygame.draw.polygon(box, (*TARGET_BEAM, 230), local, 2)
            self.surface.blit(box, (int(lo[0]) - 1, int(lo[1]) - 1))

    def _draw_robot(self, pose: NDArray[np.float64]) -> None:
        robot = self.robot
        cx, cy = (float(v) for v in robot.body_centre(pose))
        fx, fy = (float(v) for v in robot.front(pose))
        centre = self.world_to_px(cx, cy)
        r = max(4, self._len(robot.config.body_radius))
        pygame.draw.circle(self.surface, ROBOT_COLOUR, centre, r)
        pygame.draw.circle(self.surface, ROBOT_EDGE, centre, r, 2)
        # The heading tick starts off the centre, so the centre pixel keeps the robot's colour.
        k = 0.4
        start = self.world_to_px(cx + k * (fx - cx), cy + k * (fy - cy))
        pygame.draw.line(self.surface, HEADING_COLOUR, start, self.world_to_px(fx, fy), 3)
