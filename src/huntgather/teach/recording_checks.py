"""What makes a recording's header and sample lines valid, as one-line problems.

The writer checks every line before it writes it and the loader checks every line it reads, with
the same rules, so a file this package wrote always loads and a damaged one names its first bad
line and what is wrong with it.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["SAMPLE_KEYS", "header_problem", "sample_problem", "undo_problem"]

#: Keys every sample line must have; ``"tag"``, and in schema 2 ``"round"`` and ``"wheels"``,
#: are optional.
SAMPLE_KEYS = ("i", "t", "pose", "x", "command", "zeta", "v", "w", "b")
_HEADER_KEYS = ("rule", "eta", "inputs", "units", "initial_weights", "initial_bias")


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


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
    if not _is_number(header["eta"]):
        return "'eta' must be a finite number"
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
