"""Drawing a live teaching session onto a pygame surface: the arena on the left, a panel on the
right (mode, counters, the weight matrix, outputs beside the teacher's targets, the error trace).

Pure drawing: nothing here reads events or opens a window, so a frame can be drawn headless (no
display needed) and read back as an RGB array for tests and recordings.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np
import pygame
from numpy.typing import NDArray

from huntgather.config import DiscObstacle, PolygonObstacle, SegmentObstacle
from huntgather.robot import OBSTACLE, Robot
from huntgather.teaching import input_names
from huntgather.world import World

Colour = tuple[int, int, int]

# Colours after plots/trajectory.py, so the window and the figures read alike.
BACKGROUND: Colour = (250, 250, 248)
PANEL: Colour = (238, 239, 242)
FLOOR: Colour = (255, 255, 255)
WALL_COLOUR: Colour = (0x22, 0x22, 0x22)
OPEN_EDGE: Colour = (0xBB, 0xBB, 0xBB)
OBSTACLE_COLOUR: Colour = (0x4A, 0x4A, 0x4A)
TARGET_COLOUR: Colour = (0xF2, 0x8E, 0x1C)
TARGET_EDGE: Colour = (0xA3, 0x5A, 0x00)
OBSTACLE_BEAM: Colour = (0x3B, 0x7D, 0xD8)
TARGET_BEAM: Colour = (0xE0, 0x8A, 0x00)
PATH_COLOUR: Colour = (0x21, 0x66, 0xAC)
#: The robot's body: a pure colour found nowhere else in the frame (tests look for it).
ROBOT_COLOUR: Colour = (0, 90, 255)
ROBOT_EDGE: Colour = (0, 30, 90)
HEADING_COLOUR: Colour = (255, 255, 255)
TEXT: Colour = (30, 30, 30)
MUTED: Colour = (110, 110, 110)
POSITIVE: Colour = (40, 90, 220)
NEGATIVE: Colour = (215, 48, 39)
TEACH_COLOUR: Colour = (26, 150, 65)
WATCH_COLOUR: Colour = (90, 90, 160)
TAKEOVER_COLOUR: Colour = (215, 48, 39)

#: Width of the arena area on the left, pixels.
ARENA_WIDTH = 640
MARGIN = 16
#: Most path points drawn; longer paths are thinned evenly.
MAX_PATH_POINTS = 2000
#: Glyphs pygame's default font lacks, spelled out.
_SPELLED = str.maketrans({"↑": "Up", "↓": "Down", "←": "Left", "→": "Right"})
#: Beam alpha at reading 0 and at reading 1.
BEAM_ALPHA = (22, 170)


def rgb_array(surface: pygame.Surface) -> NDArray[np.uint8]:
    """The surface's pixels as a uint8 array of shape (height, width, 3)."""
    return np.ascontiguousarray(pygame.surfarray.array3d(surface).transpose(1, 0, 2))


def _short(name: str) -> str:
    """A column label: 'obstacle_left' -> 'obs L', 'previous_V0' -> 'pre V0'."""
    first, *rest = name.split("_")
    tail = " ".join(w if w[:1] == "V" else w[:1].upper() for w in rest)
    return f"{first[:3]} {tail}".strip()


def _unit_label(motors: NDArray[np.float64], i: int) -> str:
    """'V0 L', 'V1 R', 'V2 L-' ...: the unit and the motor it drives."""
    if i >= motors.shape[1]:
        return f"V{i}"
    col = motors[:, i]
    driven = np.flatnonzero(col)
    if len(driven) != 1 or motors.shape[0] != 2:
        return f"V{i}"
    k = int(driven[0])
    sign = "-" if col[k] < 0 else ""
    return f"V{i} {'LR'[k]}{sign}"


class Renderer:
    """Draws frames of a live session at a fixed size; `frame` returns the same surface each time.

    Attributes the window sets between frames: `show_help` (draw the help overlay),
    `help` (its lines), `joystick` (the joystick's name, None when there is none) and
    `message` (a short status line, e.g. where a controller was saved) and `hint` (how to open
    the help).
    """

    DEFAULT_SIZE = (1100, 700)

    def __init__(
        self, world: World | None, robot: Robot, size: tuple[int, int] = DEFAULT_SIZE
    ) -> None:
        pygame.font.init()
        self.world, self.robot, self.size = world, robot, (int(size[0]), int(size[1]))
        self.surface = pygame.Surface(self.size)
        self.font = pygame.font.Font(None, 19)
        self.small = pygame.font.Font(None, 16)
        self.big = pygame.font.Font(None, 28)
        self.show_help = False
        self.help: list[str] = []
        self.joystick: str | None = None
        self.message = ""
        self.hint = "h: help"
        self._text_cache: dict[tuple, pygame.Surface] = {}
        if world is None:
            self._layout_robot()
        else:
            self._layout(world)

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

    def _draw_path(self, path: NDArray[np.float64]) -> None:
        if len(path) < 2:
            return
        step = max(1, math.ceil(len(path) / MAX_PATH_POINTS))
        pts = path[::step, :2]
        if step > 1:
            pts = np.vstack([pts, path[-1:, :2]])
        pygame.draw.lines(self.surface, PATH_COLOUR, False, self._px(pts[:, 0], pts[:, 1]), 2)

    def _draw_beams(self, pose: NDArray[np.float64], readings: NDArray[np.float64]) -> None:
        """Each sensor's sector as a translucent wedge, more opaque the stronger its reading."""
        robot = self.robot
        x, y, th = (float(v) for v in pose)
        c, s = math.cos(th), math.sin(th)
        for k in range(robot.n_sensors):
            mx, my = robot.mount[k]
            px, py = x + c * mx - s * my, y + s * mx + c * my
            axis = th + robot.direction[k]
            arc = np.linspace(axis - robot.half_beam[k], axis + robot.half_beam[k], 13)
            rng = robot.range[k]
            pts = self._px(
                np.concatenate([[px], px + rng * np.cos(arc)]),
                np.concatenate([[py], py + rng * np.sin(arc)]),
            )
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            box = pygame.Surface((int(hi[0] - lo[0]) + 2, int(hi[1] - lo[1]) + 2), pygame.SRCALPHA)
            reading = float(np.clip(readings[k], 0.0, 1.0)) if k < len(readings) else 0.0
            alpha = round(BEAM_ALPHA[0] + (BEAM_ALPHA[1] - BEAM_ALPHA[0]) * reading)
            colour = OBSTACLE_BEAM if robot.kind[k] == OBSTACLE else TARGET_BEAM
            local = [tuple(p) for p in pts - lo]
            pygame.draw.polygon(box, (*colour, alpha), local)
            pygame.draw.polygon(box, (*colour, 120), local, 1)
            self.surface.blit(box, (int(lo[0]), int(lo[1])))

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

    # --- the panel ----------------------------------------------------------------------------

    def _text(self, text: str, pos: tuple[int, int], colour: Colour = TEXT, font=None) -> int:
        """Blit one line of text; returns its width."""
        font = font or self.font
        key = (text, colour, id(font))
        img = self._text_cache.get(key)
        if img is None:
            if len(self._text_cache) > 4000:
                self._text_cache.clear()
            img = font.render(text.translate(_SPELLED), True, colour)
            self._text_cache[key] = img
        self.surface.blit(img, pos)
        return img.get_width()

    def _draw_status(self, session, x: int, y: int) -> int:
        mode = getattr(session, "mode", "teach")
        takeover = bool(getattr(session, "takeover", False))
        label, colour = (
            ("TAKE-OVER", TAKEOVER_COLOUR)
            if takeover
            else (mode.upper(), TEACH_COLOUR if mode == "teach" else WATCH_COLOUR)
        )
        w = self._text(label, (x, y), colour, self.big)
        extras = [f"×{getattr(session, 'speed', 1):g}"]
        if getattr(session, "paused", False):
            extras.append("PAUSED")
        self._text("   ".join(extras), (x + w + 16, y + 5), TEXT)
        y += 28
        command = getattr(session, "command", None)
        self._text(f"command: {command or '—'}", (x, y))
        y += 20
        counters = (
            f"samples {session.samples}   gathered {session.gathered}   "
            f"collisions {session.collisions}   t {session.time:7.2f} s"
        )
        self._text(counters, (x, y))
        y += 20
        joystick = f"joystick: {self.joystick}" if self.joystick else "no joystick found"
        self._text(joystick, (x, y), MUTED)
        return y + 26

    def _draw_weights(self, network, x: int, y: int, width: int) -> int:
        weights = np.asarray(network.weights, dtype=float)
        bias = np.asarray(network.bias, dtype=float)
        names = [*(_short(n) for n in input_names(network)), "bias"]
        cells = np.hstack([weights, bias[:, None]])
        rows, cols = cells.shape
        label_w = 48
        cw = max(24, min(62, (width - label_w) // cols))
        ch = 24 if rows <= 4 else max(14, 96 // rows)
        self._text("weights (blue +, red −)", (x, y), MUTED, self.small)
        y += 15
        for j, name in enumerate(names):
            self._text(name[:8], (x + label_w + j * cw + 2, y), MUTED, self.small)
        y += 14
        scale = max(1e-9, float(np.max(np.abs(cells), initial=0.0)))
        motors = np.asarray(network.motors, dtype=float)
        for i in range(rows):
            self._text(_unit_label(motors, i), (x, y + ch // 2 - 6), TEXT, self.small)
            for j in range(cols):
                v = float(cells[i, j])
                a = min(1.0, abs(v) / scale) if np.isfinite(v) else 1.0
                base = POSITIVE if v >= 0 else NEGATIVE
                fill = tuple(round(255 + (c - 255) * a) for c in base)
                rect = pygame.Rect(x + label_w + j * cw, y, cw - 2, ch - 2)
                pygame.draw.rect(self.surface, fill, rect)
                ink = (255, 255, 255) if a > 0.55 else TEXT
                self._text(f"{v:+.2f}", (rect.x + 3, rect.y + ch // 2 - 6), ink, self.small)
            y += ch
        return y + 10

    def _draw_outputs(self, session, x: int, y: int, width: int) -> int:
        outputs = np.atleast_1d(np.asarray(session.outputs, dtype=float))
        targets = session.targets
        targets = None if targets is None else np.atleast_1d(np.asarray(targets, dtype=float))
        self._text("outputs V (grey) and teacher's targets ζ (orange)", (x, y), MUTED, self.small)
        y += 16
        label_w, value_w = 48, 110
        bar_w = width - label_w - value_w
        zero = x + label_w + bar_w // 2
        span = bar_w / 2 / 1.5  # pixels per unit of output, range ±1.5
        motors = np.asarray(session.network.motors, dtype=float)
        for i, v in enumerate(outputs):
            self._text(_unit_label(motors, i), (x, y + 2), TEXT, self.small)
            pygame.draw.line(self.surface, MUTED, (zero, y), (zero, y + 17))
            self._bar(zero, y + 1, float(v), span, bar_w, (120, 120, 120))
            zeta = None if targets is None or i >= len(targets) else float(targets[i])
            if zeta is not None:
                self._bar(zero, y + 10, zeta, span, bar_w, TARGET_COLOUR)
            value = f"{v:+.2f}" + ("" if zeta is None else f" / {zeta:+.2f}")
            self._text(value, (x + label_w + bar_w + 6, y + 2), TEXT, self.small)
            y += 22
        return y + 6

    def _bar(self, zero: int, y: int, v: float, span: float, bar_w: int, colour: Colour) -> None:
        if not np.isfinite(v):
            return
        length = round(float(np.clip(v, -1.5, 1.5)) * span)
        rect = pygame.Rect(min(zero, zero + length), y, max(1, abs(length)), 7)
        pygame.draw.rect(self.surface, colour, rect)

    def _draw_errors(self, errors: Sequence[float], x: int, y: int, width: int) -> int:
        values = np.asarray(list(errors), dtype=float)
        last = f"{values[-1]:.3f}" if len(values) else "—"
        self._text(f"error |ζ − V| (recent samples; last {last})", (x, y), MUTED, self.small)
        y += 16
        box = pygame.Rect(x, y, width, 80)
        pygame.draw.rect(self.surface, FLOOR, box)
        pygame.draw.rect(self.surface, OPEN_EDGE, box, 1)
        values = values[np.isfinite(values)]
        if len(values) >= 2:
            top = max(1e-6, float(values.max()))
            xs = np.linspace(box.left + 2, box.right - 3, len(values))
            ys = box.bottom - 3 - (box.height - 6) * values / top
            pts = np.rint(np.stack([xs, ys], axis=1)).astype(int)
            pygame.draw.lines(self.surface, NEGATIVE, False, pts, 2)
            self._text(f"{top:.3g}", (box.right - 40, box.top + 2), MUTED, self.small)
        return box.bottom + 10

    def _draw_help(self) -> None:
        lines = ["keys and buttons", *self.help, "", "(press the help key again to close)"]
        h = 24 + 18 * len(lines)
        w = ARENA_WIDTH - 4 * MARGIN
        overlay = pygame.Surface((w, min(h, self.size[1] - 2 * MARGIN)), pygame.SRCALPHA)
        overlay.fill((20, 20, 28, 215))
        self.surface.blit(overlay, (2 * MARGIN, MARGIN))
        for i, line in enumerate(lines):
            y = MARGIN + 12 + 18 * i
            if y > self.size[1] - MARGIN - 18:
                break
            self._text(line, (2 * MARGIN + 14, y), (245, 245, 245), self.font)

    # --- a frame ------------------------------------------------------------------------------

    def draw_arena(self, sim, path: NDArray[np.float64], readings: NDArray[np.float64]) -> None:
        """Draw robot 0 of a simulator in its world: objects, path so far, beams and body."""
        world = getattr(sim.scene, "worlds", (self.world,))[0]
        if world.config is not self._world_cfg:
            self._layout(world)
        surf = self.surface
        surf.blit(self._background, (0, 0))
        pose = np.asarray(sim.pose[0], dtype=float)
        surf.set_clip(pygame.Rect(0, 0, min(ARENA_WIDTH, self.size[0]), self.size[1]))
        self._draw_path(np.asarray(path, dtype=float).reshape(-1, 3))
        self._draw_moving_discs(sim)
        self._draw_beams(pose, readings)
        self._draw_robot(pose)
        surf.set_clip(None)

    def frame(self, session) -> pygame.Surface:
        """Draw the session as it is now; returns this renderer's surface.

        A session without a world (a real robot: no map) is drawn robot-centred: the robot in
        the middle heading up, its beams shaded by the readings.
        """
        surf = self.surface
        readings = np.asarray(session.readings, dtype=float).reshape(-1)
        if getattr(session, "world", None) is None or session.sim is None:
            if self._world_cfg is not None:
                self._layout_robot()
            surf.blit(self._background, (0, 0))
            pose = np.array([0.0, 0.0, math.pi / 2])
            surf.set_clip(pygame.Rect(0, 0, min(ARENA_WIDTH, self.size[0]), self.size[1]))
            self._draw_beams(pose, readings)
            self._draw_robot(pose)
            self._text("real robot — no map", (MARGIN, MARGIN), MUTED)
            surf.set_clip(None)
        else:
            self.draw_arena(session.sim, session.path, readings)

        x, width = ARENA_WIDTH + 18, self.size[0] - ARENA_WIDTH - 36
        y = self._draw_status(session, x, 14)
        y = self._draw_weights(session.network, x, y, width)
        y = self._draw_outputs(session, x, y, width)
        y = self._draw_errors(session.errors, x, y, width)
        if self.message:
            self._text(self.message, (x, y), TEXT, self.small)
        self._text(self.hint, (x, self.size[1] - 20), MUTED, self.small)
        if self.show_help:
            self._draw_help()
        return surf
