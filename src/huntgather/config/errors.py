"""The words of configuration errors: one ConfigError per problem, and the messages it uses.

The messages are constants so that tests (and programs) can match them without copying text.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = [
    "DID_YOU_MEAN",
    "DUPLICATE_KEY",
    "EMPTY_FILE",
    "MAPPING_SOURCE",
    "MISSING_FIELD",
    "NOT_A_FILE",
    "NOT_A_MAPPING",
    "NOT_READABLE",
    "NOT_YAML",
    "NO_SUCH_FILE",
    "TOO_DEEP",
    "UNKNOWN_KEY",
    "ConfigError",
    "FieldProblem",
    "kind_of",
    "show",
]

MAPPING_SOURCE = "<mapping>"
UNKNOWN_KEY = "unknown key {key!r}"
DID_YOU_MEAN = " (did you mean {suggestion!r}?)"
MISSING_FIELD = "missing required field"
NOT_YAML = "not valid YAML"
NO_SUCH_FILE = "no such file"
NOT_A_FILE = "expected a file, got a directory"
NOT_READABLE = "cannot read the file ({reason})"
NOT_A_MAPPING = "expected a mapping at the top level, got {kind}"
DUPLICATE_KEY = "duplicate key {key!r}"
EMPTY_FILE = "the file is empty"
TOO_DEEP = "nested deeper than {depth} levels"


class ConfigError(ValueError):
    """A configuration file (or mapping) is unusable.

    Attributes:
        source: The path as given, or ``"<mapping>"`` when a mapping was passed.
        field: Dotted path of the offending field (``"obstacles[2].radius"``), or ``""``.
        problem: What was wrong, or what was expected.
    """

    def __init__(self, source: str, field: str, problem: str) -> None:
        super().__init__(source, field, problem)
        self.source = source
        self.field = field
        self.problem = " ".join(str(problem).split())

    def __str__(self) -> str:
        if self.field:
            return f"{self.source}: {self.field}: {self.problem}"
        return f"{self.source}: {self.problem}"


class FieldProblem(ValueError):
    """Raised inside a model validator to blame a field below the model being validated.

    ``validate`` appends ``loc`` to the model's own location, so a world validator can
    report ``obstacles[3]`` rather than the world as a whole.

    Args:
        loc: Path below the model, e.g. ``("obstacles", 3)``.
        problem: What was wrong.
    """

    def __init__(self, loc: tuple[str | int, ...], problem: str) -> None:
        super().__init__(problem)
        self.loc = loc
        self.problem = problem


def kind_of(value: Any) -> str:
    """Name the YAML kind of a value, for messages ("list", "mapping", ...)."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, float):
        return "number"
    if isinstance(value, str):
        return "string"
    if isinstance(value, Mapping):
        return "mapping"
    if isinstance(value, list | tuple):
        return "list"
    return type(value).__name__


def show(value: Any) -> str:
    """Render a value as a user would have written it in YAML."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int) and abs(value) >= 10**30:
        return f"an integer of {len(str(abs(value)))} digits"
    if isinstance(value, int | float | str):
        return repr(value)
    return kind_of(value)
