"""Explaining a pydantic validation error as one line a user can act on.

A pydantic error names a location in the model's terms (union members, tuple indices); this
walks the model alongside it, so the message names the field as the user wrote it and says what
was expected there, with a did-you-mean for an unknown key.
"""

from __future__ import annotations

import difflib
import types
import typing
from collections.abc import Mapping
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel
from pydantic.fields import FieldInfo

from huntgather.config.errors import (
    DID_YOU_MEAN,
    MISSING_FIELD,
    UNKNOWN_KEY,
    ConfigError,
    FieldProblem,
    show,
)

__all__ = ["explain"]


def explain(model_cls: type[BaseModel], error: Any, label: str) -> ConfigError:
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


def _describe(kind: str, value: Any, ctx: dict[str, Any], annotation: Any, error: Any) -> str:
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


def _walk(model_cls: type[BaseModel], loc: tuple[str | int, ...]) -> tuple[list[str | int], Any]:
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


def _tags_of(model_cls: type[BaseModel], loc: tuple[str | int, ...]) -> str:
    """The accepted tags of the discriminated union at ``loc``."""
    _, tp = _walk(model_cls, loc)
    tags: list[Any] = []
    for member in typing.get_args(tp):
        member, _ = _unwrap(member)
        if _is_model(member):
            for info in member.model_fields.values():
                if typing.get_origin(info.annotation) is Literal:
                    tags.extend(typing.get_args(info.annotation))
                    break
    return ", ".join(repr(tag) for tag in tags)
