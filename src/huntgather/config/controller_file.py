"""The controller file (``controllers/*.yaml``): a single layer of units and its wiring.

Unit i computes ``V_i = g(sum_j w_ij V_j + bias_i)`` over the inputs (sensor readings
in the order of ``inputs``, then, if ``recurrent``, every unit's previous output);
``motors`` (motors × units; row 0 drives the left wheel, row 1 the right) turns unit
outputs into motor commands. Training writes its result in the same format.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import BeforeValidator, Field, field_validator, model_validator

from huntgather.config.base import ConfigModel, read_yaml, validate
from huntgather.config.errors import MISSING_FIELD, FieldProblem
from huntgather.config.limits import LIMITS, bounded

__all__ = [
    "DEFAULT_INPUTS",
    "SCHEMA_VERSION",
    "ControllerConfig",
    "controller_to_yaml",
    "dump_controller_config",
    "load_controller_config",
]

SCHEMA_VERSION = 1
"""The controller file version this huntgather reads and writes."""

DEFAULT_INPUTS: tuple[str, ...] = ("obstacle_left", "obstacle_right", "target_left", "target_right")
"""The default input order (the default robot's sensors)."""

N_MOTORS = 2


def _mask_bit(value: Any) -> Any:
    """Accept 0 and 1 as well as false and true in a mask."""
    if type(value) is int and value in (0, 1):
        return bool(value)
    return value


MaskBit = Annotated[bool, Field(strict=True), BeforeValidator(_mask_bit)]
InputName = Annotated[str, Field(strict=True, min_length=1)]
Weight = Annotated[float, bounded("weight")]
MAX_UNITS = int(LIMITS["units"].high)
MAX_INPUTS = int(LIMITS["sensors"].high)


def _default_inputs() -> list[str]:
    """A fresh list of the default inputs."""
    return list(DEFAULT_INPUTS)


class ControllerConfig(ConfigModel):
    """A single-layer network: units, weights, bias, connectivity mask and motor matrix."""

    schema_version: Annotated[int, Field(strict=True)] = SCHEMA_VERSION
    name: Annotated[str, Field(strict=True)] | None = None
    description: Annotated[str, Field(strict=True)] | None = None
    units: Literal["linear", "threshold"]
    inputs: Annotated[list[InputName], Field(min_length=1, max_length=MAX_INPUTS)] = Field(
        default_factory=_default_inputs
    )
    recurrent: Annotated[bool, Field(strict=True)] = False
    weights: Annotated[list[list[Weight]], Field(min_length=1, max_length=MAX_UNITS)]
    bias: list[Weight] | None = None
    mask: list[list[MaskBit]] | None = None
    motors: list[list[Weight]] | None = None

    @field_validator("schema_version")
    @classmethod
    def _known_version(cls, version: int) -> int:
        if version != SCHEMA_VERSION:
            raise ValueError(
                f"expected schema_version {SCHEMA_VERSION} "
                f"(this huntgather reads version {SCHEMA_VERSION}), got {version}"
            )
        return version

    @model_validator(mode="after")
    def _check_shapes(self) -> ControllerConfig:
        seen: dict[str, int] = {}
        for i, name in enumerate(self.inputs):
            if name in seen:
                raise FieldProblem(
                    ("inputs", i), f"duplicate input {name!r} (also inputs[{seen[name]}])"
                )
            seen[name] = i
        n_units = self.n_units
        width = self.n_columns
        what = (
            f"{len(self.inputs)} inputs + {n_units} recurrent"
            if self.recurrent
            else "one per input"
        )
        for i, row in enumerate(self.weights):
            if len(row) != width:
                raise FieldProblem(
                    ("weights", i), f"expected {width} values ({what}), got {len(row)}"
                )
        if self.bias is not None and len(self.bias) != n_units:
            raise FieldProblem(
                ("bias",), f"expected {n_units} values (one per unit), got {len(self.bias)}"
            )
        if self.mask is not None:
            self._check_mask(self.mask)
        self._check_motors()
        return self

    def _check_mask(self, mask: list[list[bool]]) -> None:
        """The mask has the shape of the weights, and masked-off weights are zero."""
        if len(mask) != self.n_units:
            raise FieldProblem(
                ("mask",),
                f"expected {self.n_units} rows (one per unit, like weights), got {len(mask)}",
            )
        for i, row in enumerate(mask):
            if len(row) != self.n_columns:
                raise FieldProblem(
                    ("mask", i),
                    f"expected {self.n_columns} values (like weights[{i}]), got {len(row)}",
                )
            for j, present in enumerate(row):
                if not present and self.weights[i][j] != 0:
                    raise FieldProblem(
                        ("weights", i, j),
                        f"expected 0 because mask[{i}][{j}] is false "
                        f"(no such connection), got {self.weights[i][j]!r}",
                    )

    def _check_motors(self) -> None:
        """The motor matrix is 2 × units; without one, there must be exactly 2 units."""
        n_units = self.n_units
        if self.motors is None:
            if n_units != N_MOTORS:
                raise FieldProblem(
                    ("motors",),
                    f"{MISSING_FIELD}: the default (identity) needs {N_MOTORS} units, "
                    f"got {n_units}; expected a {N_MOTORS} × {n_units} matrix "
                    "(one row per wheel, one column per unit)",
                )
            return
        if len(self.motors) != N_MOTORS:
            raise FieldProblem(
                ("motors",),
                f"expected {N_MOTORS} rows (left wheel, right wheel), got {len(self.motors)}",
            )
        for i, row in enumerate(self.motors):
            if len(row) != n_units:
                raise FieldProblem(
                    ("motors", i), f"expected {n_units} values (one per unit), got {len(row)}"
                )

    @property
    def n_units(self) -> int:
        """The number of units (rows of ``weights``)."""
        return len(self.weights)

    @property
    def n_columns(self) -> int:
        """The length of a weight row: the inputs, plus the units if recurrent."""
        return len(self.inputs) + (self.n_units if self.recurrent else 0)

    @property
    def effective_bias(self) -> list[float]:
        """The bias, with None read as zeros."""
        return list(self.bias) if self.bias is not None else [0.0] * self.n_units

    @property
    def effective_mask(self) -> list[list[bool]]:
        """The mask, with None read as every connection present."""
        if self.mask is not None:
            return [list(row) for row in self.mask]
        return [[True] * self.n_columns for _ in range(self.n_units)]

    @property
    def effective_motors(self) -> list[list[float]]:
        """The motor matrix, with None read as the identity."""
        if self.motors is not None:
            return [list(row) for row in self.motors]
        return [[1.0 if i == j else 0.0 for j in range(self.n_units)] for i in range(N_MOTORS)]


def load_controller_config(
    source: str | os.PathLike[str] | Mapping[str, Any],
) -> ControllerConfig:
    """Read and validate a controller file (or mapping).

    Args:
        source: Path to a YAML file, or an already-parsed mapping.

    Returns:
        The validated controller.

    Raises:
        ConfigError: The file is missing, not YAML, or does not describe a valid controller.
    """
    data, label = read_yaml(source)
    return validate(ControllerConfig, data, label)


class _Row(list[Any]):
    """A list that YAML writes in flow style (``[1.0, 0.0]``)."""


class _Dumper(yaml.SafeDumper):
    """A safe dumper: ``_Row`` in flow style, indented block lists, multi-line text as ``|``."""

    def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
        super().increase_indent(flow, False)


def _represent_str(dumper: yaml.SafeDumper, text: str) -> yaml.ScalarNode:
    """Write multi-line strings as literal blocks."""
    style = "|" if "\n" in text else None
    return dumper.represent_scalar("tag:yaml.org,2002:str", text, style=style)


_Dumper.add_representer(
    _Row, lambda dumper, row: dumper.represent_sequence("tag:yaml.org,2002:seq", row, True)
)
_Dumper.add_representer(str, _represent_str)


def _rows(matrix: list[list[Any]]) -> list[_Row]:
    """Mark every row of a matrix for flow style."""
    return [_Row(row) for row in matrix]


def controller_to_yaml(cfg: ControllerConfig) -> str:
    """Render a controller as YAML text in the file format :func:`load_controller_config` reads.

    Args:
        cfg: The controller.

    Returns:
        The YAML text: one top-level key per line, one flow-style line per matrix row.
    """
    data: dict[str, Any] = {"schema_version": cfg.schema_version}
    if cfg.name is not None:
        data["name"] = cfg.name
    if cfg.description is not None:
        data["description"] = cfg.description
    data["units"] = cfg.units
    data["inputs"] = _Row(cfg.inputs)
    data["recurrent"] = cfg.recurrent
    data["weights"] = _rows(cfg.weights)
    if cfg.bias is not None:
        data["bias"] = _Row(cfg.bias)
    if cfg.mask is not None:
        data["mask"] = _rows(cfg.mask)
    if cfg.motors is not None:
        data["motors"] = _rows(cfg.motors)
    return yaml.dump(
        data, Dumper=_Dumper, sort_keys=False, default_flow_style=False, allow_unicode=True
    )


def dump_controller_config(cfg: ControllerConfig, path: str | os.PathLike[str]) -> None:
    """Write a controller file atomically (a temporary file, then a rename).

    A new file gets mode 0644; an existing file keeps its mode.

    Args:
        cfg: The controller.
        path: Where to write; missing parent directories are created.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    text = controller_to_yaml(cfg)
    fd, tmp_name = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        mode = target.stat().st_mode & 0o777 if target.exists() else 0o644
        os.chmod(tmp_name, mode)
        os.replace(tmp_name, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp_name)
        raise
