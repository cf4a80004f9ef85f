"""``huntgather check FILE...``: validate world, robot, controller, bindings and recording files.

Nothing runs: each file is read by the loader its kind uses (so a file that passes here loads the
same way in every command) and one line is printed per file, ``ok`` with its kind or the first
problem. The kind comes from ``--kind`` or from the file: a ``.jsonl`` file is a recording, and a
YAML file is told by its top-level keys.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import typer

from huntgather.cli.common import EXIT_USER_ERROR, USER_ERRORS, _console, app

__all__ = ["KINDS", "check_file", "kind_of_file"]

KINDS = ("world", "robot", "controller", "bindings", "recording")

#: Top-level keys that only one kind of YAML file has.
_MARKS = {
    "controller": {"units", "weights", "schema_version", "inputs", "motors", "mask", "bias"},
    "bindings": {"drive", "mode", "joystick"},
    "world": {"arena", "obstacles", "targets", "start", "random", "gather", "on_gather", "walls"},
    "robot": {"sensors", "body_radius", "wheel_base", "max_wheel_speed", "motor", "commands"},
}


def kind_of_file(path: Path) -> str:
    """The kind of a file: a ``.jsonl`` is a recording; YAML is told by its top-level keys.

    Raises:
        ConfigError: The YAML cannot be read. ValueError: no kind fits its keys.
    """
    if path.suffix == ".jsonl":
        return "recording"
    from huntgather.config import read_yaml

    data, label = read_yaml(path, allow_empty=False)  # an empty file has no kind
    for kind, marks in _MARKS.items():
        if marks & set(data):
            return kind
    raise ValueError(f"{label}: cannot tell the kind of file from its keys; give --kind")


def _loader(kind: str) -> Callable[[Path], Any]:
    if kind == "world":
        from huntgather.config import load_world_config

        return load_world_config
    if kind == "robot":
        from huntgather.config import load_robot_config

        return load_robot_config
    if kind == "controller":
        from huntgather.sim.presets import load_controller

        return load_controller
    if kind == "bindings":
        from huntgather.live.controls import load_bindings

        return load_bindings
    from huntgather.teach.recording import load_recording

    return load_recording


def check_file(path: Path, kind: str | None = None) -> str:
    """Load one file as its kind; return that kind.

    Raises:
        ConfigError, RecordingError, ValueError, OSError: the first problem, as one line.
    """
    kind = kind or kind_of_file(path)
    if kind not in KINDS:
        raise ValueError(f"--kind: expected one of {', '.join(KINDS)}, got {kind!r}")
    _loader(kind)(path)
    return kind


@app.command("check")
def check_command(
    files: Annotated[list[Path], typer.Argument(help="Files to validate.")],
    kind: Annotated[
        str | None,
        typer.Option("--kind", help=f"One of {', '.join(KINDS)}; default: told by the file."),
    ] = None,
) -> None:
    """Validate files without running anything: one line per file, exit status 2 on a problem."""
    console = _console()
    bad = 0
    for path in files:
        try:
            found = check_file(path, kind)
        except USER_ERRORS as exc:
            bad += 1
            text = " ".join(str(exc).split())
            typer.secho(f"error: {text}", err=True, fg=typer.colors.RED)
        else:
            console.print(f"{path}: ok ({found})", highlight=False)
    if bad:
        raise typer.Exit(EXIT_USER_ERROR)
