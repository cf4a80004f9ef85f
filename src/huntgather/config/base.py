"""Reading and validating the YAML files a user writes.

Everything that goes wrong while loading a configuration surfaces as one
:class:`ConfigError` (``huntgather.config.errors``), whose message
is a single line naming the file, the field and what was expected, e.g.::

    worlds/x.yaml: obstacles[2].radius: expected a number > 0, got -1
"""

from __future__ import annotations

import copy
import os
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from huntgather.config.errors import (
    DUPLICATE_KEY,
    EMPTY_FILE,
    MAPPING_SOURCE,
    NO_SUCH_FILE,
    NOT_A_FILE,
    NOT_A_MAPPING,
    NOT_READABLE,
    NOT_YAML,
    TOO_DEEP,
    ConfigError,
    kind_of,
)
from huntgather.config.explain import explain
from huntgather.config.limits import MAX_DEPTH, bounded
from huntgather.config.reading import NOT_REGULAR, UnreadableFile, read_regular
from huntgather.files import bundled_hint

__all__ = [
    "ConfigModel",
    "NonNegativeNumber",
    "Number",
    "Point",
    "PositiveNumber",
    "read_yaml",
    "validate",
]

Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]
"""A finite real number (a YAML int or float; booleans and strings are refused)."""
PositiveNumber = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0)]
"""A finite number > 0."""
NonNegativeNumber = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0)]
"""A finite number >= 0."""
Coordinate = Annotated[float, bounded("coordinate")]
"""A coordinate in metres, finite and within the documented range (config.limits)."""
Point = tuple[Coordinate, Coordinate]
"""A point ``[x, y]`` in metres."""

ModelT = TypeVar("ModelT", bound=BaseModel)


class ConfigModel(BaseModel):
    """Base of every configuration model: unknown keys are errors, values are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class _Loader(yaml.SafeLoader):
    """A safe loader that refuses duplicate keys, unhashable keys and deep nesting."""

    _depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                # PyYAML's stubs leave peek_event untyped.
                mark = self.peek_event().start_mark  # type: ignore[no-untyped-call]
                raise yaml.composer.ComposerError(
                    None, None, TOO_DEEP.format(depth=MAX_DEPTH), mark
                )
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if not isinstance(key, typing.Hashable):
                raise yaml.constructor.ConstructorError(
                    None, None, f"expected a text key, got a {kind_of(key)}", key_node.start_mark
                )
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, DUPLICATE_KEY.format(key=key), key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def read_yaml(
    source: str | os.PathLike[str] | Mapping[str, Any], allow_empty: bool = True
) -> tuple[dict[str, Any], str]:
    """Read a YAML file with a safe loader, or copy a mapping.

    Only a regular file of at most ``MAX_FILE_BYTES`` is read, nested at most ``MAX_DEPTH``
    deep (config.limits), so a FIFO, a huge file or a deeply nested one is a one-line error.

    Args:
        source: A path, or an already-parsed mapping.
        allow_empty: Read an empty file as ``{}`` (an empty bindings file means the
            defaults); False refuses it (an empty world would silently run an empty arena).

    Returns:
        ``(data, label)``: the top-level mapping (``{}`` for an allowed empty file) and the
        label used in error messages (the path as given, or ``"<mapping>"``).

    Raises:
        ConfigError: The file is missing, unreadable, not YAML, or not a mapping.
    """
    if isinstance(source, Mapping):
        return copy.deepcopy(dict(source)), MAPPING_SOURCE
    label = os.fspath(source)
    if Path(label).is_dir():
        raise ConfigError(label, "", NOT_A_FILE)
    try:
        text = read_regular(label).decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(label, "", NOT_READABLE.format(reason="not UTF-8 text")) from None
    except UnreadableFile as exc:
        if exc.missing:
            raise ConfigError(label, "", NO_SUCH_FILE + bundled_hint(label)) from None
        if exc.problem.startswith(NOT_REGULAR.split("{")[0]):
            raise ConfigError(label, "", exc.problem) from None
        raise ConfigError(label, "", NOT_READABLE.format(reason=exc.problem)) from None
    try:
        data = yaml.load(text, Loader=_Loader)  # _Loader is a SafeLoader subclass
    except yaml.YAMLError as exc:
        raise ConfigError(label, "", _yaml_problem(exc)) from None
    except RecursionError:
        raise ConfigError(label, "", TOO_DEEP.format(depth=MAX_DEPTH)) from None
    if data is None:
        if not allow_empty:
            raise ConfigError(label, "", EMPTY_FILE)
        return {}, label
    if not isinstance(data, dict):
        raise ConfigError(label, "", NOT_A_MAPPING.format(kind=kind_of(data)))
    return data, label


def _yaml_problem(exc: yaml.YAMLError) -> str:
    """Turn a PyYAML exception into ``not valid YAML (line L, column C): ...``."""
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""
    problem = getattr(exc, "problem", None) or str(exc)
    context = getattr(exc, "context", None)
    detail = f"{context}: {problem}" if context else problem
    return f"{NOT_YAML}{where}: {detail}"


def validate(model_cls: type[ModelT], data: Any, source: str | os.PathLike[str]) -> ModelT:
    """Validate ``data`` against ``model_cls``, reporting the first problem as a ConfigError.

    An unknown key is reported before any other problem, since a misspelt key also
    makes the intended field look missing.

    Args:
        model_cls: The pydantic model to build.
        data: The parsed YAML (a mapping).
        source: The label for messages (see :func:`read_yaml`).

    Returns:
        The validated model.

    Raises:
        ConfigError: The data does not fit the model.
    """
    label = os.fspath(source)
    if not isinstance(data, Mapping):
        raise ConfigError(label, "", NOT_A_MAPPING.format(kind=kind_of(data)))
    try:
        return model_cls.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        unknown = [error for error in errors if error["type"] == "extra_forbidden"]
        raise explain(model_cls, (unknown or errors)[0], label) from None
