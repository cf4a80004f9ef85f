"""What every experiment hands back, and the small helpers they share.

An experiment is one module per paper figure with ``KEY``, ``TITLE`` and
``run(out_dir, progress) -> Section``. The section is everything the report needs: the paper's
words, what was run and measured (Markdown), the figures written, and the numbers behind them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

Progress = Callable[[str], None]
"""Called with short status messages ("running 100 worlds") while an experiment works."""


@dataclass
class Section:
    """One figure's part of the report.

    Attributes:
        key: short name, e.g. "fig1".
        title: heading, e.g. "Fig 1 — the four basic wirings".
        paper: the paper's own words about this figure (quoted).
        body: Markdown: what was run, what was measured, a table of numbers.
        figures: PNG file names relative to the output directory.
        metrics: JSON-ready numbers backing the body.
    """

    key: str
    title: str
    paper: str
    body: str
    figures: list[str]
    metrics: dict


def quiet(progress: Progress | None) -> Progress:
    """The progress callback, or one that ignores messages."""
    return progress if progress is not None else (lambda _message: None)


def table(headers: Sequence[str], rows: Sequence[Sequence[Any]], align: str = "") -> str:
    """A Markdown table; align gives one of "l", "r" per column (default: left, then right)."""
    align = align or "l" + "r" * (len(headers) - 1)
    rule = ["---:" if a == "r" else "---" for a in align]
    lines = ["| " + " | ".join(headers) + " |", "| " + " | ".join(rule) + " |"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def fmt(value: float | None, digits: int = 2, unit: str = "") -> str:
    """A number for a table: fixed digits, "—" for None or NaN."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    return f"{value:.{digits}f}{unit}"


def jsonable(value: Any) -> Any:
    """Numpy scalars and arrays (nested in dicts and lists) as plain Python values."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        v = float(value)
        return None if math.isnan(v) or math.isinf(v) else v
    return value


def wrap_angle(angle: float) -> float:
    """An angle in radians wrapped to (-pi, pi]."""
    return float(math.pi - (math.pi - angle) % (2.0 * math.pi))
