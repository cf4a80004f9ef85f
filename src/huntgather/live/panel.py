"""The live window's side panel: mode and counters, the weight matrix, outputs beside the
teacher's targets, the error trace and the help overlay.

A mixin of the Renderer: it draws onto the renderer's surface with its fonts.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pygame
from numpy.typing import NDArray

from huntgather.live.palette import (
    ARENA_WIDTH,
    FLOOR,
    MARGIN,
    MUTED,
    NEGATIVE,
    OPEN_EDGE,
    POSITIVE,
    TAKEOVER_COLOUR,
    TARGET_COLOUR,
    TEACH_COLOUR,
    TEXT,
    WATCH_COLOUR,
    Colour,
)
from huntgather.teach.online import input_names

#: Glyphs pygame's default font lacks, spelled out.
_SPELLED = str.maketrans({"↑": "Up", "↓": "Down", "←": "Left", "→": "Right"})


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


class PanelDrawing:
    """Drawing of the panel; needs `surface`, `size`, the fonts, `help`, `joystick`."""

    surface: pygame.Surface
    size: tuple[int, int]
    font: pygame.font.Font
    small: pygame.font.Font
    big: pygame.font.Font
    help: list[str]
    joystick: str | None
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
