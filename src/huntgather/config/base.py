"""Reading and validating the YAML files a user writes.

Everything that goes wrong while loading a configuration surfaces as one
:class:`ConfigError`, whose message is a single line naming the file, the field
and what was expected, e.g.::

    worlds/x.yaml: obstacles[2].radius: expected a number > 0, got -1
"""

from __future__ import annotations

import copy
import difflib
import os
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any, Literal, TypeVar, Union

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from pydantic.fields import FieldInfo

__all__ = [
    "DID_YOU_MEAN",
    "DUPLICATE_KEY",
    "MAPPING_SOURCE",
    "MISSING_FIELD",
    "NOT_A_FILE",
    "NOT_A_MAPPING",
    "NOT_READABLE",
    "NOT_YAML",
    "NO_SUCH_FILE",
    "UNKNOWN_KEY",
    "ConfigError",
    "ConfigModel",
    "FieldProblem",
    "NonNegativeNumber",
    "Number",
    "Point",
    "PositiveNumber",
    "read_yaml",
    "validate",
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

Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]
"""A finite real number (a YAML int or float; booleans and strings are refused)."""
PositiveNumber = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0)]
"""A finite number > 0."""
NonNegativeNumber = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0)]
"""A finite number >= 0."""
Point = tuple[Number, Number]
"""A point ``[x, y]`` in metres."""

ModelT = TypeVar("ModelT", bound=BaseModel)


class ConfigModel(BaseModel):
    """Base of every configuration model: unknown keys are errors, values are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True)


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


class _Loader(yaml.SafeLoader):
    """A safe loader that refuses duplicate keys in a mapping."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if isinstance(key, typing.Hashable) and key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, DUPLICATE_KEY.format(key=key), key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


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
    if isinstance(value, int | float | str):
        return repr(value)
    return kind_of(value)


def read_yaml(source: str | os.PathLike | Mapping) -> tuple[dict, str]:
    """Read a YAML file with a safe loader, or copy a mapping.

    Args:
        source: A path, or an already-parsed mapping.

    Returns:
        ``(data, label)``: the top-level mapping (``{}`` for an empty file) and the
        label used in error messages (the path as given, or ``"<mapping>"``).

    Raises:
        ConfigError: The file is missing, unreadable, not YAML, or not a mapping.
    """
    if isinstance(source, Mapping):
        return copy.deepcopy(dict(source)), MAPPING_SOURCE
    label = os.fspath(source)
    path = Path(label)
    if not path.exists():
        raise ConfigError(label, "", NO_SUCH_FILE)
    if path.is_dir():
        raise ConfigError(label, "", NOT_A_FILE)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise ConfigError(label, "", NOT_READABLE.format(reason="not UTF-8 text")) from None
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ConfigError(label, "", NOT_READABLE.format(reason=reason.lower())) from None
    try:
        data = yaml.load(text, Loader=_Loader)  # _Loader is a SafeLoader subclass
    except yaml.YAMLError as exc:
        raise ConfigError(label, "", _yaml_problem(exc)) from None
    if data is None:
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


def validate(model_cls: type[ModelT], data: Any, source: str | os.PathLike) -> ModelT:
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
        raise _translate(model_cls, (unknown or errors)[0], label) from None


def _translate(model_cls: type[BaseModel], error: Any, label: str) -> ConfigError:
    """Turn one pydantic error dict into a ConfigError."""
    kind = error["type"]
    loc = tuple(error["loc"])
    value = error.get("input")
    ctx = error.get("ctx") or {}

    if kind == "value_error" and isinstance(ctx.get("error"), FieldProblem):
        problem_exc: FieldProblem = ctx["error"]
        parts, _ = _walk(model_cls, loc + tuple(problem_exc.loc))
        return ConfigError(label, _dotted(parts), problem_exc.problem)

    if kind == "extra_forbidden":
        parts, owner = _walk(model_cls, loc[:-1])
        key = loc[-1]
        problem = UNKNOWN_KEY.format(key=key)
        names = _field_names(owner)
        if isinstance(key, str) and names:
            close = difflib.get_close_matches(key, names, n=1)
            if close:
                problem += DID_YOU_MEAN.format(suggestion=close[0])
        return ConfigError(label, _dotted(parts), problem)

    if kind == "missing" and loc:
        parent_parts, parent = _walk(model_cls, loc[:-1])
        if typing.get_origin(parent) is tuple and isinstance(value, list | tuple):
            count = len(typing.get_args(parent))
            return ConfigError(
                label, _dotted(parent_parts), f"expected {count} values, got {len(value)}"
            )

    if kind in ("union_tag_invalid", "union_tag_not_found"):
        parts, _ = _walk(model_cls, loc)
        tag_name = str(ctx.get("discriminator", "")).strip("'")
        field = _dotted([*parts, tag_name]) if tag_name else _dotted(parts)
        expected = ctx.get("expected_tags") or _tags_of(model_cls, loc)
        if kind == "union_tag_not_found":
            return ConfigError(label, field, f"{MISSING_FIELD} (one of {expected})")
        tag = value.get(tag_name, ctx.get("tag")) if isinstance(value, Mapping) else ctx.get("tag")
        return ConfigError(label, field, f"expected one of {expected}, got {show(tag)}")

    if kind == "invalid_key":
        parts, _ = _walk(model_cls, loc[:-1])
        return ConfigError(label, _dotted(parts), f"expected text keys, got key {show(value)}")

    parts, annotation = _walk(model_cls, loc)
    return ConfigError(label, _dotted(parts), _describe(kind, value, ctx, annotation, error))


_EXPECTED = {
    "float_type": "expected a number",
    "float_parsing": "expected a number",
    "finite_number": "expected a finite number",
    "int_type": "expected a whole number",
    "int_parsing": "expected a whole number",
    "int_from_float": "expected a whole number",
    "bool_type": "expected true or false",
    "bool_parsing": "expected true or false",
    "string_type": "expected a string",
    "list_type": "expected a list",
    "dict_type": "expected a mapping",
    "model_type": "expected a mapping",
    "model_attributes_type": "expected a mapping",
}
"""What each simple pydantic error type expected, in words."""


def _describe(kind: str, value: Any, ctx: dict, annotation: Any, error: Any) -> str:
    """A person-readable 'expected ..., got ...' for one pydantic error type."""
    got = f", got {show(value)}"
    if kind == "missing":
        return MISSING_FIELD
    if kind == "tuple_type":
        count = len(typing.get_args(annotation)) if typing.get_origin(annotation) is tuple else 0
        return (f"expected a list of {count} numbers" if count else "expected a list") + got
    if kind in _EXPECTED:
        return _EXPECTED[kind] + got
    bounds = {
        "greater_than": ("gt", ">"),
        "greater_than_equal": ("ge", ">="),
        "less_than": ("lt", "<"),
        "less_than_equal": ("le", "<="),
    }
    if kind in bounds:
        key, sign = bounds[kind]
        return f"expected a number {sign} {_number(ctx.get(key))}{got}"
    if kind in ("too_short", "too_long"):
        actual = ctx.get("actual_length")
        if typing.get_origin(annotation) is tuple and Ellipsis not in typing.get_args(annotation):
            return f"expected {len(typing.get_args(annotation))} values, got {actual}"
        if kind == "too_short":
            return f"expected at least {_items(ctx.get('min_length'))}, got {actual}"
        return f"expected at most {_items(ctx.get('max_length'))}, got {actual}"
    if kind == "literal_error":
        options = _literal_options(annotation) or ctx.get("expected", "")
        return f"expected one of {options}{got}"
    if kind in ("value_error", "assertion_error"):
        err = ctx.get("error")
        return str(err) if err is not None else str(error.get("msg", ""))
    return f"{error.get('msg', kind)}{got}"


def _items(count: Any) -> str:
    """``1`` -> ``"1 item"``, ``3`` -> ``"3 items"``."""
    return f"{count} item" if count == 1 else f"{count} items"


def _number(value: Any) -> str:
    """Format a bound compactly: 0.0 -> '0', 0.25 -> '0.25'."""
    return f"{value:g}" if isinstance(value, int | float) else str(value)


def _dotted(parts: list[str | int]) -> str:
    """Render a location: ``["obstacles", 2, "radius"]`` -> ``"obstacles[2].radius"``."""
    out = ""
    for part in parts:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def _unwrap(tp: Any) -> tuple[Any, Any]:
    """Strip ``Annotated`` and ``Optional`` from a type; return (type, discriminator)."""
    discriminator = None
    while True:
        if typing.get_origin(tp) is Annotated:
            for meta in getattr(tp, "__metadata__", ()):
                if isinstance(meta, FieldInfo) and meta.discriminator is not None:
                    discriminator = meta.discriminator
            tp = typing.get_args(tp)[0]
            continue
        if _is_union(tp):
            members = [arg for arg in typing.get_args(tp) if arg is not type(None)]
            if len(members) == 1:
                tp = members[0]
                continue
        return tp, discriminator


def _is_union(tp: Any) -> bool:
    """True for ``X | Y`` and ``typing.Union[X, Y]``."""
    return typing.get_origin(tp) in (Union, types.UnionType)


def _is_model(tp: Any) -> bool:
    """True when ``tp`` is a pydantic model class."""
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def _lookup(model: type[BaseModel], key: Any) -> FieldInfo | None:
    """Find a model's field by name or alias."""
    for name, info in model.model_fields.items():
        if key in (name, info.alias, info.validation_alias):
            return info
    return None


def _union_member(tp: Any, discriminator: Any, tag: Any) -> Any:
    """Pick the member of a discriminated union whose tag field admits ``tag``."""
    for member in typing.get_args(tp):
        member, _ = _unwrap(member)
        if not _is_model(member):
            continue
        info = member.model_fields.get(str(discriminator))
        if info is not None and tag in typing.get_args(info.annotation):
            return member
    return None


def _walk(model_cls: type[BaseModel], loc: tuple) -> tuple[list[str | int], Any]:
    """Follow a pydantic location through the model classes.

    Drops the tag elements pydantic inserts for discriminated unions.

    Returns:
        The cleaned location and the (unwrapped) annotation found at its end.
    """
    tp: Any = model_cls
    discriminator = None
    parts: list[str | int] = []
    for item in loc:
        tp, inner = _unwrap(tp)
        discriminator = discriminator or inner
        if discriminator is not None and _is_union(tp):
            member = _union_member(tp, getattr(discriminator, "discriminator", discriminator), item)
            discriminator = None
            if member is not None:
                tp = member
                continue
            tp = Any
        discriminator = None
        parts.append(item)
        origin = typing.get_origin(tp)
        args = typing.get_args(tp)
        if _is_model(tp):
            info = _lookup(tp, item)
            tp = info.annotation if info is not None else Any
            discriminator = info.discriminator if info is not None else None
        elif origin is list and args:
            tp = args[0]
        elif origin is tuple and args:
            if len(args) == 2 and args[1] is Ellipsis:
                tp = args[0]
            else:
                tp = args[item] if isinstance(item, int) and item < len(args) else Any
        else:
            tp = Any
    tp, _ = _unwrap(tp)
    return parts, tp


def _field_names(model: Any) -> list[str]:
    """Every key a model accepts: field names and aliases."""
    if not _is_model(model):
        return []
    names: list[str] = []
    for name, info in model.model_fields.items():
        names.append(name)
        if isinstance(info.alias, str) and info.alias != name:
            names.append(info.alias)
    return names


def _literal_options(annotation: Any) -> str:
    """``Literal['a', 'b']`` -> ``"'a', 'b'"`` (empty if not a Literal)."""
    if typing.get_origin(annotation) is not Literal:
        return ""
    return ", ".join(repr(option) for option in typing.get_args(annotation))


def _tags_of(model_cls: type[BaseModel], loc: tuple) -> str:
    """The accepted tags of the discriminated union at ``loc``."""
    _, tp = _walk(model_cls, loc)
    tags = []
    for member in typing.get_args(tp):
        member, _ = _unwrap(member)
        if _is_model(member):
            for info in member.model_fields.values():
                if typing.get_origin(info.annotation) is Literal:
                    tags.extend(typing.get_args(info.annotation))
                    break
    return ", ".join(repr(tag) for tag in tags)
