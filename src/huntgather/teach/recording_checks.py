"""What makes a recording's header and sample lines valid, as one-line problems.

The writer checks every line before it writes it and the loader checks every line it reads, with
the same rules, so a file this package wrote always loads and a damaged one names its first bad
line and what is wrong with it.
"""

from __future__ import annotations

import json
import math
from typing import Any

from huntgather.config.limits import LIMITS, MAX_DEPTH

__all__ = ["SAMPLE_KEYS", "header_problem", "parse_line", "sample_problem", "undo_problem"]

#: Keys every sample line must have; ``"tag"``, and in schema 2 ``"round"`` and ``"wheels"``,
#: are optional.
SAMPLE_KEYS = ("i", "t", "pose", "x", "command", "zeta", "v", "w", "b")
_HEADER_KEYS = ("rule", "eta", "inputs", "units", "initial_weights", "initial_bias")


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not allowed")


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    obj: dict[str, Any] = {}
    for key, value in pairs:
        if key in obj:
            raise ValueError(f"duplicate key {key!r}")
        obj[key] = value
    return obj


def _depth(value: Any) -> int:
    """How deeply lists and objects nest in a parsed line (iteratively: no recursion)."""
    deepest, stack = 0, [(value, 1)]
    while stack:
        item, level = stack.pop()
        if isinstance(item, dict | list):
            deepest = max(deepest, level)
            children = item.values() if isinstance(item, dict) else item
            stack.extend((child, level + 1) for child in children)
    return deepest


def parse_line(line: str) -> Any:
    """Parse one JSON line of a recording strictly.

    NaN and Infinity, a duplicate key (which would otherwise silently win) and nesting deeper
    than ``MAX_DEPTH`` (config.limits) are refused.

    Raises:
        ValueError: The line is not such JSON; the message says why.
    """
    try:
        value = json.loads(line, parse_constant=_reject_constant, object_pairs_hook=_unique_keys)
    except RecursionError:
        raise ValueError(f"nested deeper than {MAX_DEPTH} levels") from None
    if _depth(value) > MAX_DEPTH:
        raise ValueError(f"nested deeper than {MAX_DEPTH} levels")
    return value


def _is_number(value: Any) -> bool:
    """A finite int or float (not a bool); an integer too large for a float is not."""
    if not isinstance(value, int | float) or isinstance(value, bool):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def _weights_problem(key: str, value: Any) -> str | None:
    """Entries of a weight-like list of lists outside the weight limit (config.limits)."""
    limit = LIMITS["weight"]
    rows = value if value and isinstance(value[0], list) else [value]
    if any(not limit.holds(float(v)) for row in rows for v in row):
        return f"{key!r} entries must be {limit.describe()}"
    return None


def _vector_problem(key: str, value: Any, width: int) -> str | None:
    if not isinstance(value, list) or not all(_is_number(v) for v in value):
        return f"{key!r} must be a list of {width} finite numbers"
    if len(value) != width:
        return f"{key!r} has width {len(value)}, expected width {width}"
    return None


def _matrix_problem(key: str, value: Any, rows: int, cols: int) -> str | None:
    if not isinstance(value, list) or len(value) != rows:
        return f"{key!r} must be {rows} x {cols} (units x weights)"
    for row in value:
        problem = _vector_problem(key, row, cols)
        if problem:
            return f"{key!r} must be {rows} x {cols} (units x weights): {problem}"
    return None


def header_problem(header: dict[str, Any]) -> str | None:
    """What is wrong with a header's learning fields, or None."""
    missing = [k for k in _HEADER_KEYS if k not in header]
    if missing:
        return f"missing key {missing[0]!r}"
    if header["units"] not in ("linear", "threshold"):
        return f"'units' must be 'linear' or 'threshold', got {header['units']!r}"
    inputs = header["inputs"]
    if not isinstance(inputs, list) or not all(isinstance(n, str) for n in inputs):
        return "'inputs' must be a list of sensor names"
    if not 1 <= len(inputs) <= LIMITS["sensors"].high:
        return f"'inputs' must name 1 to {int(LIMITS['sensors'].high)} sensors, got {len(inputs)}"
    from huntgather.teach.rules import RULES  # the rules' registry (imported late: numpy)

    if header["rule"] not in RULES:
        return f"'rule' must be one of {', '.join(RULES)}, got {header['rule']!r}"
    if not _is_number(header["eta"]):
        return "'eta' must be a finite number"
    if header["rule"] != "least-squares" and not LIMITS["eta"].holds(float(header["eta"])):
        return f"'eta' must be {LIMITS['eta'].describe()}, got {header['eta']!r}"
    bias = header["initial_bias"]
    if not isinstance(bias, list) or not bias:
        return "'initial_bias' must be a non-empty list of numbers"
    weights = header["initial_weights"]
    if not (isinstance(weights, list) and weights and isinstance(weights[0], list)):
        return "'initial_weights' must be a list of rows, one per unit"
    cols = len(weights[0])
    if cols < len(inputs):
        return f"'initial_weights' rows must have at least {len(inputs)} weights (one per input)"
    problem = _vector_problem("initial_bias", bias, len(bias)) or _matrix_problem(
        "initial_weights", weights, len(bias), cols
    )
    if problem:
        return problem
    problem = _weights_problem("initial_weights", weights) or _weights_problem("initial_bias", bias)
    if problem:
        return problem
    problem = _notes_problem(header.get("notes"), len(bias))
    if problem:
        return problem
    mask = header.get("mask")
    if mask is not None and (
        not isinstance(mask, list)
        or len(mask) != len(bias)
        or not all(
            isinstance(r, list) and len(r) == cols and all(isinstance(m, bool) for m in r)
            for r in mask
        )
    ):
        return f"'mask' must be null or {len(bias)} x {cols} booleans"
    return None


def _notes_problem(notes: Any, units: int) -> str | None:
    """What is wrong with the header's notes (a mapping; ``motors`` 2 x units), or None."""
    if notes is None:
        return None
    if not isinstance(notes, dict):
        return "'notes' must be null or an object"
    motors = notes.get("motors")
    if motors is None:
        return None
    return _matrix_problem("notes.motors", motors, 2, units) or _weights_problem(
        "notes.motors", motors
    )


def sample_problem(sample: dict[str, Any], header: dict[str, Any], index: int) -> str | None:
    """What is wrong with one (plain) sample given its header, or None."""
    if not isinstance(sample, dict):
        return "a sample must be a JSON object"
    missing = [k for k in SAMPLE_KEYS if k not in sample]
    if missing:
        return f"missing key {missing[0]!r}"
    if sample["i"] != index or isinstance(sample["i"], bool):
        return f"'i' is {sample['i']!r}, expected {index}"
    if not _is_number(sample["t"]):
        return "'t' must be a finite number"
    if not isinstance(sample["command"], str):
        return "'command' must be a string"
    if "tag" in sample and not isinstance(sample["tag"], str):
        return "'tag' must be a string"
    if "round" in sample and not (
        isinstance(sample["round"], int)
        and not isinstance(sample["round"], bool)
        and sample["round"] >= 0
    ):
        return "'round' must be a whole number >= 0"
    if "wheels" in sample and (
        not isinstance(sample["wheels"], list)
        or not sample["wheels"]
        or not all(_is_number(v) for v in sample["wheels"])
    ):
        return "'wheels' must be a non-empty list of finite numbers"
    units = len(header["initial_bias"])
    cols = len(header["initial_weights"][0])
    return (
        _vector_problem("pose", sample["pose"], 3)
        or _vector_problem("x", sample["x"], len(header["inputs"]))
        or _vector_problem("zeta", sample["zeta"], units)
        or _vector_problem("v", sample["v"], units)
        or _matrix_problem("w", sample["w"], units, cols)
        or _vector_problem("b", sample["b"], units)
    )


def undo_problem(line: dict[str, Any], count: int) -> str | None:
    """What is wrong with an undo line ``{"undo": k, "t": t}`` after count samples, or None."""
    k = line["undo"]
    if not isinstance(k, int) or isinstance(k, bool) or not 0 <= k <= count:
        return f"'undo' must be a sample index from 0 to {count}, got {k!r}"
    if not _is_number(line.get("t")):
        return "an undo line's 't' must be a finite number"
    return None
