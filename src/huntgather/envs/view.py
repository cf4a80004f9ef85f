"""Pictures of a Gymnasium episode: the live window's arena drawing, without its side panel."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from huntgather.sim.robot import Robot

try:
    import pygame
except ImportError as exc:  # pragma: no cover - depends on the install
    raise ImportError(
        "rendering a huntgather environment needs pygame: pip install 'huntgather[live]'"
    ) from exc

from huntgather.live.render import ARENA_WIDTH, Renderer, rgb_array

#: Frame size in pixels (width, height): the live window's arena area.
SIZE = (ARENA_WIDTH, ARENA_WIDTH)


class ArenaView:
    """Draws robot 0 of a simulator; in human mode also shows it in a window."""

    def __init__(self, robot: Robot, human: bool = False) -> None:
        self.human = human
        if human:
            pygame.display.init()
            self.window = pygame.display.set_mode(SIZE)
            pygame.display.set_caption("huntgather")
            self.clock = pygame.time.Clock()
        self.renderer = Renderer(None, robot, size=SIZE)

    def draw(self, sim, path: NDArray[np.float64], readings: NDArray[np.float64]) -> NDArray:
        """The frame as an RGB array (height, width, 3)."""
        self.renderer.draw_arena(sim, path, readings)
        return rgb_array(self.renderer.surface)

    def show(self, fps: int) -> None:
        """Put the last frame in the window, keeping it responsive, at most fps frames a second."""
        pygame.event.pump()
        self.window.blit(self.renderer.surface, (0, 0))
        pygame.display.flip()
        self.clock.tick(fps)

    def close(self) -> None:
        """Close the window."""
        if self.human:
            pygame.display.quit()
