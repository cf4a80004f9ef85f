"""Every numeric command-line option, checked against its range (config.limits) before it runs.

The table below names, for each numeric option, the range (a key of ``LIMITS``) it must fit.
:func:`with_limits` walks the built command tree and attaches the check to every int or float
option, and refuses to build a tree with a numeric option the table does not name, so a new
option cannot slip through unchecked. The memory estimates size a command's work before it
allocates anything (docs/limits.md).
"""

from __future__ import annotations

import typing
from pathlib import Path
from typing import Annotated, Any

import typer

from huntgather.config.limits import LIMITS, check

__all__ = [
    "EVAL_BYTES_PER_WORLD",
    "OPTION_LIMITS",
    "ForceOption",
    "episode_bytes",
    "evaluation_bytes",
    "fresh_output",
    "numeric_options",
    "with_limits",
]

#: The range every numeric option must fit, by option name (keys of config.limits.LIMITS).
OPTION_LIMITS: dict[str, str] = {
    "--worlds": "worlds",
    "--seeds": "worlds",
    "--seconds": "seconds",
    "--max-seconds": "seconds",
    "--try-seconds": "seconds",
    "--rounds": "seconds",
    "--delay": "delay",
    "--obstacle-weight": "obstacle_weight",
    "--seed": "seed",
    "--density": "random_objects",
    "--targets": "random_objects",
    "--jobs": "jobs",
    "--repeats": "repeats",
    "--eta": "eta",
    "--power-t": "power_t",
    "--average": "samples",
    "--samples": "samples",
    "--learn-hz": "rate",
    "--rate-hz": "rate",
    "--passes": "passes",
    "--baud": "baud",
    "--local-port": "local_port",
}

ForceOption = Annotated[
    bool, typer.Option("--force", help="Overwrite output files that already exist.")
]

#: Bytes an evaluation keeps per world (its metrics and bookkeeping; measured peak ~1.4 KiB).
EVAL_BYTES_PER_WORLD = 2048
#: Bytes a recorded episode keeps per 10 ms step and per logged value (float64).
_BYTES_PER_VALUE = 8
_STEP = 0.01


def episode_bytes(seconds: float, sensors: int, units: int, worlds: int = 1) -> float:
    """The memory a recorded run plans: per step a pose (3), readings, outputs, motors (2), rest."""
    steps = seconds / _STEP + 1
    return steps * worlds * (3 + sensors + units + 2 + 1) * _BYTES_PER_VALUE


def evaluation_bytes(worlds: int) -> float:
    """The memory an evaluation (or a sweep) of ``worlds`` runs plans to keep."""
    return float(worlds) * EVAL_BYTES_PER_WORLD


def fresh_output(path: Path | None, option: str, force: bool = False) -> Path | None:
    """Check, before any work, that an output can be written and would not replace a file.

    Raises:
        ValueError: the file exists (and ``force`` is not given), is a directory, or its
            folder is missing and cannot be made.
    """
    if path is None:
        return None
    if path.is_dir():
        raise ValueError(f"{option} {path}: is a directory; expected a file to write")
    if path.exists() and not force:
        raise ValueError(f"{option} {path}: already exists; refusing to overwrite it (--force)")
    parent = path.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise ValueError(f"{option} {path}: {parent} is not a directory")
    return path


def _numeric(param: Any) -> bool:
    descriptor = getattr(param, "type_descriptor", None)
    if descriptor is None or getattr(param, "is_flag", False):
        return False
    annotation = descriptor.annotation
    return any(a in (int, float) for a in (typing.get_args(annotation) or (annotation,)))


def numeric_options(command: Any, path: tuple[str, ...] = ()) -> list[tuple[tuple[str, ...], Any]]:
    """Every int or float option in a built command tree, with the command path it belongs to."""
    found = []
    for name, sub in getattr(command, "commands", {}).items():
        found += numeric_options(sub, (*path, name))
    found += [(path, p) for p in getattr(command, "params", []) if _numeric(p)]
    return found


def _limited(name: str, option: str, previous: Any) -> Any:
    def callback(ctx: Any, param: Any, value: Any) -> Any:
        if value is not None:
            check(name, value, option)
        return previous(ctx, param, value) if previous is not None else value

    callback.limit = name  # type: ignore[attr-defined]
    return callback


def with_limits(command: Any) -> Any:
    """Attach the range check of OPTION_LIMITS to every numeric option of a built command.

    Raises:
        KeyError: a numeric option has no entry in OPTION_LIMITS (a new option must get one).
    """
    for path, param in numeric_options(command):
        option = param.opts[0]
        if option not in OPTION_LIMITS:
            raise KeyError(f"{' '.join(path)} {option}: a numeric option with no range")
        if getattr(param.callback, "limit", None) is None:
            name = OPTION_LIMITS[option]
            assert name in LIMITS, name
            param.callback = _limited(name, option, param.callback)
    return command
