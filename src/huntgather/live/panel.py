"""The live window's side panel, drawn beside the arena.

It shows the mode and counters, the wheel targets asked for, the weight matrix, the network's
outputs V beside the teacher's targets ζ, the readings, the error trace, the live score, a
legend, and the help card (keys, and how to teach).

A mixin of the Renderer: it draws onto the renderer's surface with its fonts. The session is
read through getattr with fallbacks, so a session without a live score, rounds or a record of
who drove is drawn without them.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from typing import Any

import numpy as np
import pygame
from numpy.typing import NDArray

from huntgather.live.palette import (
    ARENA_WIDTH,
    FLOOR,
    LEGEND_ROBOT,
    MARGIN,
    MUTED,
    NEGATIVE,
    NETWORK_PATH,
    OBSTACLE_BEAM,
    OBSTACLE_COLOUR,
    OPEN_EDGE,
    PATH_COLOUR,
    POSITIVE,
    TAKEOVER_COLOUR,
    TARGET_BEAM,
    TARGET_COLOUR,
    TEACH_COLOUR,
    TEXT,
    WATCH_COLOUR,
    Colour,
)
from huntgather.sim.robot import OBSTACLE
from huntgather.teach.online import input_names

#: Characters in a line of the live score's advice.
ADVICE_WIDTH = 56
#: Glyphs pygame's default font lacks, spelled out.
_SPELLED = str.maketrans({"↑": "Up", "↓": "Down", "←": "Left", "→": "Right"})


def _short(name: str) -> str:
    """A column label: 'obstacle_left' -> 'obs L', 'previous_V0' -> 'pre V0'."""
    first, *rest = name.split("_")
    tail = " ".join(w if w[:1] == "V" else w[:1].upper() for w in rest)
    return f"{first[:3]} {tail}".strip()


def _field(source: Any, name: str, default: Any = None) -> Any:
    """A field of the live score, whether a mapping or an object."""
    if isinstance(source, dict):
        return source.get(name, default)
    return getattr(source, name, default)


def _rate(value: Any) -> str:
    return f"{float(value):5.2f}" if isinstance(value, int | float) else "  —"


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


class PanelDrawing:
    """Drawing of the panel; needs `surface`, `size`, the fonts, `help`, `joystick`."""

    surface: pygame.Surface
    size: tuple[int, int]
    font: pygame.font.Font
    small: pygame.font.Font
    big: pygame.font.Font
    help: list[str]
    tips: list[str]
    joystick: str | None
    drive: Any
    message: str
    hint: str
    _text_cache: dict[tuple, pygame.Surface]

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
        round_ = getattr(session, "round", None)
        if round_ is not None:
            extras.append(f"round {round_}")
        self._text("   ".join(extras), (x + w + 16, y + 5), TEXT)
        y += 28
        self._text(self._drive_line(session), (x, y))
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

    def _drive_line(self, session) -> str:
        """What the person asks for: the graded wheel targets, or the plain command.

        In watch mode, unless the person takes over, the network drives whatever is held: the
        line says so rather than what the keys ask.
        """
        drive = self.drive
        scheme = f"keys {drive.scheme}" if drive is not None else "keys"
        if getattr(session, "mode", "teach") == "watch" and not getattr(session, "takeover", False):
            return f"{scheme}   the network drives (hold take-over to correct it)"
        wheels = None if drive is None else drive.wheels
        if wheels is not None:
            return f"{scheme}   wheels asked  L {wheels[0]:+.2f}  R {wheels[1]:+.2f}"
        command = getattr(session, "command", None)
        if isinstance(command, str):
            return f"{scheme}   command: {command}"
        return f"{scheme}   — (nothing held: the robot waits)"

    def draw_panel(self, session, readings: NDArray[np.float64]) -> None:
        """The whole panel, top to bottom, then the status message and the help hint."""
        x, width = ARENA_WIDTH + 18, self.size[0] - ARENA_WIDTH - 36
        y = self._draw_status(session, x, 12)
        y = self._draw_weights(session.network, x, y, width)
        y = self._draw_outputs(session, x, y, width)
        y = self._draw_readings(readings, x, y, width)
        y = self._draw_errors(session.errors, x, y, width)
        y = self._draw_score(getattr(session, "score", None), x, y)
        self._draw_legend(x, max(y, self.size[1] - 96), width)
        if self.message:
            self._text(self.message, (x, self.size[1] - 38), TEXT, self.small)
        self._text(self.hint, (x, self.size[1] - 20), MUTED, self.small)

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
        """Per unit: the network's own output V for the readings now beside the teacher's target ζ.

        V is grey; ζ, the target of the last teaching step, orange.
        """
        outputs = getattr(session, "network_outputs", None)
        if outputs is None:
            outputs = session.outputs
        outputs = np.atleast_1d(np.asarray(outputs, dtype=float))
        targets = session.targets
        targets = None if targets is None else np.atleast_1d(np.asarray(targets, dtype=float))
        self._text("network's output V (grey), your target ζ (orange)", (x, y), MUTED, self.small)
        y += 16
        label_w, value_w = 48, 120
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
            value = f"V {v:+.2f}" + ("   ζ  —" if zeta is None else f"   ζ {zeta:+.2f}")
            self._text(value, (x + label_w + bar_w + 6, y + 2), TEXT, self.small)
            y += 22
        return y + 4

    def _draw_readings(self, readings: NDArray[np.float64], x: int, y: int, width: int) -> int:
        """The readings as labelled bars from 0 to 1, in their beams' colours."""
        robot = getattr(self, "robot", None)
        names = robot.names if robot is not None else [f"s{k}" for k in range(len(readings))]
        kinds = robot.kind if robot is not None else np.zeros(len(readings), int)
        self._text("readings (what the robot senses)", (x, y), MUTED, self.small)
        y += 15
        label_w, value_w = 104, 40
        bar_w = width - label_w - value_w
        for k, value in enumerate(readings):
            name = names[k] if k < len(names) else f"s{k}"
            self._text(name, (x, y), TEXT, self.small)
            box = pygame.Rect(x + label_w, y + 1, bar_w, 9)
            pygame.draw.rect(self.surface, FLOOR, box)
            v = float(value) if np.isfinite(value) else 0.0
            colour = OBSTACLE_BEAM if kinds[k] == OBSTACLE else TARGET_BEAM
            fill = box.copy()
            fill.width = round(bar_w * float(np.clip(v, 0.0, 1.0)))
            if fill.width:
                pygame.draw.rect(self.surface, colour, fill)
            pygame.draw.rect(self.surface, OPEN_EDGE, box, 1)
            self._text(f"{v:.2f}", (box.right + 6, y), TEXT, self.small)
            y += 14
        return y + 6

    def _draw_score(self, score: Any, x: int, y: int) -> int:
        """The live score, when the session keeps one.

        Gathered and collisions a minute of the weights now and of the reference controller on the
        same worlds, and the best kept.
        """
        if score is None:
            return y
        samples, age = _field(score, "samples"), _field(score, "age")
        head = "live score (per minute"
        if isinstance(samples, int | float):
            head += f", {samples:g} worlds"
        if isinstance(age, int | float):
            head += f", {age:.0f} s ago"
        self._text(head + ")", (x, y), MUTED, self.small)
        y += 15
        self._text("                 gathered   collisions", (x, y), MUTED, self.small)
        y += 14
        rows = [("these weights", score)]
        rows.append((str(_field(score, "reference", "reference")), None))
        best = _field(score, "best")
        if best is not None:
            rows.append(("best so far", best))
        for label, source in rows:
            if source is None:  # the reference's numbers are ref_ fields of the score
                g, c = _field(score, "ref_gathered"), _field(score, "ref_collisions")
            else:
                g, c = _field(source, "gathered"), _field(source, "collisions")
            self._text(label[:16], (x, y), TEXT, self.small)
            self._text(f"{_rate(g)}      {_rate(c)}", (x + 110, y), TEXT, self.small)
            y += 14
        advice = _field(score, "advice")
        if isinstance(advice, str):
            for line in textwrap.wrap(advice, ADVICE_WIDTH):
                self._text(line, (x, y + 2), TEACH_COLOUR, self.small)
                y += 14
        return y + 6

    def _draw_legend(self, x: int, y: int, width: int) -> None:
        """What the colours of the arena mean, in two columns."""
        items = [
            ("robot", LEGEND_ROBOT, "disc"),
            ("obstacle", OBSTACLE_COLOUR, "box"),
            ("ball", TARGET_COLOUR, "disc"),
            ("obstacle beam", OBSTACLE_BEAM, "box"),
            ("target beam", TARGET_BEAM, "outline"),
            ("teacher's path", PATH_COLOUR, "line"),
            ("network's path", NETWORK_PATH, "line"),
        ]
        col = width // 2
        for i, (label, colour, shape) in enumerate(items):
            cx, cy = x + (i % 2) * col, y + (i // 2) * 14
            if shape == "disc":
                pygame.draw.circle(self.surface, colour, (cx + 6, cy + 6), 5)
            elif shape in ("box", "outline"):
                width = 2 if shape == "outline" else 0
                pygame.draw.rect(self.surface, colour, (cx + 1, cy + 1, 11, 10), width)
            else:
                pygame.draw.line(self.surface, colour, (cx, cy + 6), (cx + 12, cy + 6), 3)
            self._text(label, (cx + 18, cy), TEXT, self.small)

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
        box = pygame.Rect(x, y, width, 56)
        pygame.draw.rect(self.surface, FLOOR, box)
        pygame.draw.rect(self.surface, OPEN_EDGE, box, 1)
        values = values[np.isfinite(values)]
        if len(values) >= 2:
            top = max(1e-6, float(values.max()))
            xs = np.linspace(box.left + 2, box.right - 3, len(values))
            ys = box.bottom - 3 - (box.height - 6) * values / top
            pts = np.rint(np.stack([xs, ys], axis=1)).astype(int)
            # pygame takes an array of points; its stubs ask for a Sequence.
            pygame.draw.lines(self.surface, NEGATIVE, False, pts, 2)  # type: ignore[arg-type]
            self._text(f"{top:.3g}", (box.right - 40, box.top + 2), MUTED, self.small)
        return box.bottom + 10

    def _draw_help(self) -> None:
        """The help card over the arena: the keys on the left, how to teach on the right."""
        w, h = ARENA_WIDTH - 2 * MARGIN, self.size[1] - 2 * MARGIN
        overlay = pygame.Surface((w, h), pygame.SRCALPHA)
        overlay.fill((20, 20, 28, 225))
        self.surface.blit(overlay, (MARGIN, MARGIN))
        white, line = (245, 245, 245), 16
        left = ["keys and buttons", *self.help, "", "(press the help key again to close)"]
        for i, text in enumerate(left):
            y = MARGIN + 10 + line * i
            if y > self.size[1] - MARGIN - line:
                break
            self._text(text, (MARGIN + 12, y), white, self.small)
        x = MARGIN + round(0.56 * w)
        for i, text in enumerate(["how to teach", *getattr(self, "tips", [])]):
            self._text(text, (x, MARGIN + 10 + line * i), white, self.small)
