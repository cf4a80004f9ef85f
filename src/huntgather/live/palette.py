"""Colours and sizes of the live window, after plots/trajectory.py, so window and figures match."""

from __future__ import annotations

Colour = tuple[int, int, int]

BACKGROUND: Colour = (250, 250, 248)
PANEL: Colour = (238, 239, 242)
FLOOR: Colour = (255, 255, 255)
WALL_COLOUR: Colour = (0x22, 0x22, 0x22)
OPEN_EDGE: Colour = (0xBB, 0xBB, 0xBB)
OBSTACLE_COLOUR: Colour = (0x4A, 0x4A, 0x4A)
TARGET_COLOUR: Colour = (0xF2, 0x8E, 0x1C)
TARGET_EDGE: Colour = (0xA3, 0x5A, 0x00)
OBSTACLE_BEAM: Colour = (0x3B, 0x7D, 0xD8)
#: Green, far from the balls' orange, so a target beam never hides a ball.
TARGET_BEAM: Colour = (0x1A, 0xA0, 0x48)
#: The path where the person drove (teach, take-over) and where the network drove (watch).
PATH_COLOUR: Colour = (0x21, 0x66, 0xAC)
NETWORK_PATH: Colour = (0xB0, 0x3A, 0xC8)
#: The robot's body: a pure colour found nowhere else in the frame (tests look for it).
ROBOT_COLOUR: Colour = (0, 90, 255)
ROBOT_EDGE: Colour = (0, 30, 90)
#: The legend's robot: one step off the body's colour, which stays unique in the frame.
LEGEND_ROBOT: Colour = (0, 91, 255)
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
#: Beam alpha at reading 0 and at reading 1.
BEAM_ALPHA = (22, 170)
#: The robot's-eye view: the map outside the sensors' sectors keeps this much of its
#: brightness, of 255 (64: darkened by 75 %).
FOG_SHADE = 64
