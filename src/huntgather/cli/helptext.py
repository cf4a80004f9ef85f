"""What ``huntgather --help`` and each ``COMMAND --help`` show beyond the options.

The panels the commands are grouped in, an example or two of every command, and the live
window's keys.

The examples are real command lines that work as written from any folder (bundled names such
as ``--world paper-arena``, outputs under ``out/``); a test runs every one of them. Nothing here
loads anything heavy at import (the window's key table is read on demand): ``--help`` stays
light.
"""

from __future__ import annotations

from typing import Any

__all__ = ["EXAMPLES", "PANELS", "apply", "default_key_lines", "epilog", "examples_of"]

#: The panels of ``huntgather --help``, in order, with their commands in order.
PANELS: dict[str, tuple[str, ...]] = {
    "Run and look": ("run", "presets", "check"),
    "Teach": ("teach", "drive", "replay", "export"),
    "Real robot": ("robot",),
    "Evaluate at scale": ("eval", "sweep", "bench"),
    "Reproduce": ("reproduce", "compile"),
}
#: A command named in no panel is listed last, in this one.
OTHER_PANEL = "Other"

#: A lesson the examples of replay, check and export learn from first (a recording to use).
_LESSON = "huntgather teach --world paper-arena --teacher tapping --out out/tapping"

#: One or two command lines for each command, shown under "Example:" in its --help; each fits
#: an 80-column terminal (WIDTH characters), so that it is not wrapped.
EXAMPLES: dict[str, tuple[str, ...]] = {
    "run": (
        "huntgather run --world paper-arena --seconds 60 --seed 1 --out out/run",
        "huntgather run --world office-1 --seconds 20 --video out/office.gif",
    ),
    "presets": ("huntgather presets",),
    "check": (_LESSON, "huntgather check out/tapping/controller.yaml out/tapping/*.jsonl"),
    "teach": (_LESSON, "huntgather teach --world office-1 --rule perceptron --out out/perceptron"),
    "drive": (
        "huntgather drive --world paper-arena",
        "huntgather drive --controller paper-fig4b --rule perceptron --mode watch",
    ),
    "replay": (_LESSON, "huntgather replay out/tapping/teaching-*.jsonl --passes 5"),
    "export": (_LESSON, "huntgather export out/tapping/*.jsonl --dataset-id huntgather/tapping-v0"),
    "robot": (
        "huntgather robot --port /dev/ttyUSB0 --robot corgi --controller corgi-fig7",
        "huntgather robot --udp robot:9000 --robot corgi --controller corgi-handwired",
    ),
    "eval": (
        "huntgather eval --controller paper-fig4b --worlds 200 --json out/eval.json",
        "huntgather eval --controller paper-fig2 --controller love --plot out/c.png",
    ),
    "sweep": (
        "huntgather sweep --controllers paper-fig2,love --densities 0,6,12 --jobs 2",
        "huntgather sweep --controllers paper-fig4b --scheduler local --jobs 2",
    ),
    "bench": ("huntgather bench --quick", "huntgather bench --json out/bench.json"),
    "reproduce": (
        "huntgather reproduce fig1 fig3 --out out/paper",
        "huntgather reproduce all --out out/paper",
    ),
    "compile": ("huntgather compile",),
}
#: The widest example line (80 columns less the help's margins).
WIDTH = 76


def epilog(lines: tuple[str, ...] | list[str], heading: str = "Example") -> str:
    """The examples as an epilog: a heading, then a line each (rich markup escaped)."""
    from rich.markup import escape

    title = f"{heading}{'s' if len(lines) > 1 else ''}:"
    return "\n".join([title, *(escape(line) for line in lines)])


def examples_of(text: str | None) -> list[str]:
    """The command lines of an epilog: its lines that start with ``huntgather``."""
    lines = (line.strip() for line in (text or "").splitlines())
    return [line.replace("\\[", "[") for line in lines if line.startswith("huntgather ")]


def default_key_lines() -> list[str]:
    """The window's own default keys and their words, as its help card lists them.

    ``help_lines(default_bindings())`` of :mod:`huntgather.live.help_card` (the key table loads
    neither pydantic nor numpy).
    """
    from huntgather.live.controls import default_bindings
    from huntgather.live.help_card import help_lines

    return help_lines(default_bindings())


def keys_epilog(width: int = WIDTH) -> str:
    """The live window's default keys, for ``drive --help``.

    Whole entries ("↑/W forward") packed into lines of at most width characters, "; " between
    them.
    """
    from rich.markup import escape

    try:
        entries = default_key_lines()[1:]  # the first names the key scheme, which --keys shows
    except Exception:  # the help of every command must not fail for one listing (a test fails)
        return ""
    lines: list[str] = []
    for entry in entries:
        if lines and len(lines[-1]) + 2 + len(entry) <= width:
            lines[-1] += f"; {entry}"
        else:
            lines.append(entry)
    heading = "Keys (the defaults; --bindings FILE changes them; H in the window shows them):"
    return "\n".join([heading, *(escape(line) for line in lines)])


def apply(app: Any) -> None:
    """Put each registered command of app in its panel, in the panels' order.

    Each command gets its examples (and, for drive, the keys) as its epilog.
    """
    order = [name for names in PANELS.values() for name in names]
    panel_of = {name: panel for panel, names in PANELS.items() for name in names}
    app.registered_commands.sort(
        key=lambda c: order.index(c.name) if c.name in order else len(order)
    )
    for info in app.registered_commands:
        info.rich_help_panel = panel_of.get(info.name, OTHER_PANEL)
        parts = [epilog(EXAMPLES[info.name])] if info.name in EXAMPLES else []
        if info.name == "drive" and (keys := keys_epilog()):
            parts.append(keys)
        if parts:
            info.epilog = "\n\n".join(parts)
