"""Pictures of a Gymnasium episode: the live window's arena drawing and a strip of readings.

A frame is the arena (objects, path, beams, body) over a strip that shows every sensor's reading
as a bar, the episode's time and its score (targets gathered, collisions), so a video made with
Gymnasium's ``RecordVideo`` shows what the robot sensed and how it is doing, not the map alone.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from huntgather.sim.robot import OBSTACLE, Robot

try:
    import pygame
except ImportError as exc:  # pragma: no cover - depends on the install
    raise ImportError(
        "rendering a huntgather environment needs pygame: pip install 'huntgather[live]'"
    ) from exc

from huntgather.live.palette import ARENA_WIDTH, OBSTACLE_BEAM, PANEL, TARGET_BEAM, TEXT
from huntgather.live.render import Renderer, rgb_array

#: Height of the strip of readings, time and score under the arena (pixels).
STRIP = 56
#: Frame size in pixels (width, height): the live window's arena area and the strip.
SIZE = (ARENA_WIDTH, ARENA_WIDTH + STRIP)


class ArenaView:
    """Draws robot 0 of a simulator; in human mode also shows it in a window."""

    def __init__(self, robot: Robot, human: bool = False) -> None:
        self.human, self.robot = human, robot
        if human:
            pygame.display.init()
            self.window = pygame.display.set_mode(SIZE)
            pygame.display.set_caption("huntgather")
            self.clock = pygame.time.Clock()
        self.renderer = Renderer(None, robot, size=(ARENA_WIDTH, ARENA_WIDTH))
        self.surface = pygame.Surface(SIZE)

    def draw(self, sim: Any, path: NDArray[np.float64], readings: NDArray[np.float64]) -> NDArray:
        """The frame as an RGB array (height, width, 3)."""
        self.renderer.draw_arena(sim, path, readings)
        self.surface.blit(self.renderer.surface, (0, 0))
        self._draw_strip(sim, readings)
        return rgb_array(self.surface)

    def _draw_strip(self, sim: Any, readings: NDArray[np.float64]) -> None:
        top, surf, robot = ARENA_WIDTH, self.surface, self.robot
        pygame.draw.rect(surf, PANEL, (0, top, SIZE[0], STRIP))
        font = self.renderer.font
        score = (
            f"t {sim.time:6.1f} s   gathered {int(sim.gathered[0])}   "
            f"collisions {int(sim.collisions[0])}"
        )
        surf.blit(font.render(score, True, TEXT), (10, top + 6))
        n = robot.n_sensors
        width = (SIZE[0] - 20) // max(n, 1)
        for j in range(n):
            x, y, h = 10 + j * width, top + 26, STRIP - 32
            reading = float(np.clip(readings[j], 0.0, 1.0)) if j < len(readings) else 0.0
            colour = OBSTACLE_BEAM if robot.kind[j] == OBSTACLE else TARGET_BEAM
            pygame.draw.rect(surf, TEXT, (x, y, width - 6, h), 1)
            pygame.draw.rect(surf, colour, (x + 1, y + 1, round((width - 8) * reading), h - 2))
            label = self.renderer.small.render(robot.names[j], True, TEXT)
            surf.blit(label, (x + 4, y + (h - label.get_height()) // 2))

    def show(self, fps: int) -> None:
        """Put the last frame in the window, keeping it responsive, at most fps frames a second."""
        pygame.event.pump()
        self.window.blit(self.surface, (0, 0))
        pygame.display.flip()
        self.clock.tick(fps)

    def close(self) -> None:
        """Close the window."""
        if self.human:
            pygame.display.quit()


class _Fixed:
    """Discs at the places they have now, for one row: what the drawing asks of a disc set."""

    def __init__(self, source: Any, row: int, t: float, width: Any, height: Any) -> None:
        x, y = source.positions(t, width, height)
        self.x, self.y = x[row : row + 1], y[row : row + 1]
        self.dynamic = bool(getattr(source, "dynamic", False))
        self.on, self.kind = source.on[row : row + 1], source.kind[row : row + 1]
        self.r = source.r[row : row + 1]

    def positions(self, t: float, width: Any, height: Any) -> tuple[NDArray, NDArray]:
        return self.x, self.y


def row_view(sim: Any, row: int) -> SimpleNamespace:
    """Row `row` of a batched simulator as robot 0 of a batch of one, for drawing."""
    scene, t = sim.scene, sim.time
    one = slice(row, row + 1)
    return SimpleNamespace(
        time=t,
        pose=sim.pose[one],
        present=sim.present[one],
        gathered=sim.gathered[one],
        collisions=sim.collisions[one],
        targets=_Fixed(sim.targets, row, t, scene.width, scene.height),
        scene=SimpleNamespace(
            worlds=[scene.worlds[row]],
            width=scene.width[one],
            height=scene.height[one],
            discs=_Fixed(scene.discs, row, t, scene.width, scene.height),
        ),
    )
