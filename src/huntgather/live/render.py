"""Drawing a live teaching session onto a pygame surface: the arena left, a panel right.

The panel shows the mode, counters, the weight matrix, outputs beside the teacher's targets, the
readings, the error trace, the live score and a legend.

The arena (`huntgather.live.arena_drawing`) and the panel (`huntgather.live.panel`) are drawn
by the Renderer's two mixins; the arena has two views, "map" and "robot" (the robot's-eye
view, which shows only what the sensors can sense).

Pure drawing: nothing here reads events or opens a window, so a frame can be drawn headless (no
display needed) and read back as an RGB array for tests and recordings.
"""

from __future__ import annotations

import math
import os

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np
import pygame
from numpy.typing import NDArray

from huntgather.config import WorldConfig
from huntgather.live.arena_drawing import ArenaDrawing
from huntgather.live.palette import ARENA_WIDTH, MARGIN, MUTED
from huntgather.live.panel import PanelDrawing
from huntgather.sim.robot import Robot
from huntgather.sim.world import World

VIEWS = ("map", "robot", "auto")
#: The view a teaching person gets unless they ask for another ("auto": this one while
#: teaching, the map while watching).
DEFAULT_VIEW = "robot"


def rgb_array(surface: pygame.Surface) -> NDArray[np.uint8]:
    """The surface's pixels as a uint8 array of shape (height, width, 3)."""
    return np.ascontiguousarray(pygame.surfarray.array3d(surface).transpose(1, 0, 2))


class Renderer(ArenaDrawing, PanelDrawing):
    """Draws frames of a live session at a fixed size; `frame` returns the same surface each time.

    Attributes the window sets between frames: `show_help` (draw the help overlay),
    `help` (its lines), `joystick` (the joystick's name, None when there is none) and
    `message` (a short status line, e.g. where a controller was saved), `hint` (how to open
    the help), `view` ("map", "robot" or "auto": the robot's-eye view while teaching, the map
    while watching) and `drive` (the graded.DriveInput whose wheel targets the panel shows).
    """

    DEFAULT_SIZE = (1100, 700)

    def __init__(
        self,
        world: World | None,
        robot: Robot,
        size: tuple[int, int] = DEFAULT_SIZE,
        view: str = "map",
    ) -> None:
        if view not in VIEWS:
            raise ValueError(f"unknown view {view!r}; known: {', '.join(VIEWS)}")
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
        self.view = view
        self.drive = None
        self._fog: pygame.Surface | None = None
        self._fog_grey: pygame.Surface | None = None
        self._text_cache: dict[tuple, pygame.Surface] = {}
        self._world_cfg: WorldConfig | None = None  # the world laid out (None: no map)
        if world is None:
            self._layout_robot()
        else:
            self._layout(world)

    def view_now(self, session) -> str:
        """The view drawn for the session now: "auto" is DEFAULT_VIEW while teaching."""
        if self.view != "auto":
            return self.view
        return DEFAULT_VIEW if getattr(session, "mode", "teach") == "teach" else "map"

    # --- a frame ------------------------------------------------------------------------------

    def draw_arena(
        self,
        sim,
        path: NDArray[np.float64],
        readings: NDArray[np.float64],
        view: str = "map",
        drivers=None,
    ) -> None:
        """Draw robot 0 of a simulator in its world: objects, path so far, beams and body.

        In the "robot" view the map outside the sensors' sectors is fogged (the robot is not).
        """
        world = getattr(sim.scene, "worlds", (self.world,))[0]
        assert world is not None  # a map to draw: the simulator's world, or the renderer's
        if world.config is not self._world_cfg:
            self._layout(world)
        surf = self.surface
        surf.blit(self._background, (0, 0))
        pose = np.asarray(sim.pose[0], dtype=float)
        surf.set_clip(pygame.Rect(0, 0, min(ARENA_WIDTH, self.size[0]), self.size[1]))
        self._draw_path(np.asarray(path, dtype=float).reshape(-1, 3), drivers)
        # beams under the balls and moving discs, so a ball in a beam keeps its colour; the
        # fog leaves the sectors, so it never darkens a beam
        self._draw_beams(pose, readings)
        self._draw_moving_discs(sim)
        if view == "robot":
            self._draw_fog(pose)
            self._draw_balls_in_view(sim, pose)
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
            drivers = getattr(session, "path_drivers", None)
            view = self.view_now(session)
            self.draw_arena(session.sim, session.path, readings, view, drivers)
            if view == "robot":
                self._text("robot's-eye view", (MARGIN + 4, MARGIN + 4), (235, 235, 235))

        self.draw_panel(session, readings)
        if self.show_help:
            self._draw_help()
        return surf
