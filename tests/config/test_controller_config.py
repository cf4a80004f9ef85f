"""Tests for the controller file: shapes, defaults, round trip and error messages."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from huntgather.config import (
    DEFAULT_INPUTS,
    MISSING_FIELD,
    NO_SUCH_FILE,
    NOT_YAML,
    ConfigError,
    ControllerConfig,
    dump_controller_config,
    load_controller_config,
)

SPEC_CONTROLLER = """\
units: linear              # or threshold
inputs: [obstacle_left, obstacle_right, target_left, target_right]   # sensor names, in order
weights: [[0.0, -0.7, -1.2, 0.0], [-0.9, 0.0, 0.0, -1.2]]          # one row per unit (an example)
bias: [1.0, 1.0]
motors: [[1, 0], [0, 1]]   # motors × units, fixed; default identity
"""

ZEROS = [[0.0] * 4, [0.0] * 4]


def base(**extra: object) -> dict:
    """A valid two-unit linear controller, with overrides."""
    return {"units": "linear", "weights": ZEROS, **extra}


def error_for(data: dict) -> ConfigError:
    """Validate a mapping that must fail and return the error."""
    with pytest.raises(ConfigError) as info:
        load_controller_config(data)
    assert "\n" not in str(info.value)
    assert info.value.source == "<mapping>"
    return info.value


def test_spec_example_loads(tmp_path: Path) -> None:
    path = tmp_path / "c.yaml"
    path.write_text(SPEC_CONTROLLER, encoding="utf-8")
    cfg = load_controller_config(path)
    assert cfg.units == "linear" and cfg.n_units == 2
    assert cfg.inputs == list(DEFAULT_INPUTS)
    assert cfg.weights[1] == [-0.9, 0.0, 0.0, -1.2]
    assert cfg.motors == [[1.0, 0.0], [0.0, 1.0]]
    assert cfg.schema_version == 1


def test_defaults() -> None:
    cfg = load_controller_config(base())
    assert cfg.inputs == list(DEFAULT_INPUTS)
    assert not cfg.recurrent
    assert (cfg.bias, cfg.mask, cfg.motors) == (None, None, None)
    assert cfg.effective_bias == [0.0, 0.0]
    assert cfg.effective_mask == [[True] * 4, [True] * 4]
    assert cfg.effective_motors == [[1.0, 0.0], [0.0, 1.0]]
    assert cfg.n_columns == 4


def test_real_robot_four_units() -> None:
    cfg = load_controller_config(
        {
            "units": "threshold",
            "weights": [[0.0] * 4] * 4,
            "motors": [[1, -1, 0, 0], [0, 0, 1, -1]],
        }
    )
    assert cfg.n_units == 4
    assert cfg.effective_motors == [[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0]]


def test_recurrent_row_length() -> None:
    cfg = load_controller_config(base(recurrent=True, weights=[[0.0] * 6] * 2))
    assert cfg.n_columns == 6
    err = error_for(base(recurrent=True))
    assert err.field == "weights[0]"
    assert err.problem == "expected 6 values (4 inputs + 2 recurrent), got 4"


def test_mask_accepts_booleans_and_bits() -> None:
    cfg = load_controller_config(base(mask=[[1, 0, True, False], [True, True, 1, 1]]))
    assert cfg.mask == [[True, False, True, False], [True, True, True, True]]
    assert cfg.effective_mask == cfg.mask


@pytest.mark.parametrize(
    ("data", "field", "problem"),
    [
        (
            base(weights=[[0.0] * 4, [0.0] * 3]),
            "weights[1]",
            "expected 4 values (one per input), got 3",
        ),
        (base(weights=[]), "weights", "expected at least 1 item, got 0"),
        (base(bias=[1.0]), "bias", "expected 2 values (one per unit), got 1"),
        (base(mask=[[True] * 4]), "mask", "expected 2 rows (one per unit, like weights), got 1"),
        (
            base(mask=[[True] * 4, [True] * 3]),
            "mask[1]",
            "expected 4 values (like weights[1]), got 3",
        ),
        (
            base(mask=[[True] * 4, [True, 2, True, True]]),
            "mask[1][1]",
            "expected true or false, got 2",
        ),
        (base(motors=[[1, 0]]), "motors", "expected 2 rows (left wheel, right wheel), got 1"),
        (base(motors=[[1, 0], [0, 1, 0]]), "motors[1]", "expected 2 values (one per unit), got 3"),
        (base(inputs=[]), "inputs", "expected at least 1 item, got 0"),
        (base(inputs=["a", "b", "a", "c"]), "inputs[2]", "duplicate input 'a' (also inputs[0])"),
        (base(units="adaline"), "units", "expected one of 'linear', 'threshold', got 'adaline'"),
        (base(recurrent="no"), "recurrent", "expected true or false, got 'no'"),
        (
            base(weights=[[0.0, math.nan, 0.0, 0.0], [0.0] * 4]),
            "weights[0][1]",
            "expected a finite number, got nan",
        ),
        (
            base(weights=[[0.0] * 4, [0.0, 0.0, 0.0, math.inf]]),
            "weights[1][3]",
            "expected a finite number, got inf",
        ),
        (base(bias=[0.0, -math.inf]), "bias[1]", "expected a finite number, got -inf"),
        (base(weights=[[0.0] * 4, "none"]), "weights[1]", "expected a list, got 'none'"),
        (base(name=7), "name", "expected a string, got 7"),
    ],
)
def test_shape_and_value_errors(data: dict, field: str, problem: str) -> None:
    err = error_for(data)
    assert (err.field, err.problem) == (field, problem)


def test_masked_off_weight_must_be_zero() -> None:
    err = error_for(base(weights=[[0.0, 0.5, 0.0, 0.0], [0.0] * 4], mask=[[1, 0, 1, 1], [1] * 4]))
    assert err.field == "weights[0][1]"
    assert "mask[0][1] is false" in err.problem and "got 0.5" in err.problem


def test_identity_motors_need_two_units() -> None:
    err = error_for(base(weights=[[0.0] * 4] * 4))
    assert err.field == "motors"
    assert err.problem.startswith(MISSING_FIELD)
    assert "2 × 4" in err.problem


def test_schema_version() -> None:
    assert load_controller_config(base(schema_version=1)).schema_version == 1
    err = error_for(base(schema_version=2))
    assert err.field == "schema_version"
    assert err.problem.startswith("expected schema_version 1 (this huntgather reads version 1)")


def test_missing_and_unknown_keys() -> None:
    err = error_for({"weights": ZEROS})
    assert str(err) == f"<mapping>: units: {MISSING_FIELD}"
    err = error_for({"units": "linear"})
    assert str(err) == f"<mapping>: weights: {MISSING_FIELD}"
    err = error_for({"units": "linear", "weight": ZEROS})
    assert str(err) == "<mapping>: unknown key 'weight' (did you mean 'weights'?)"
    err = error_for(base(biases=[0, 0]))
    assert err.problem == "unknown key 'biases' (did you mean 'bias'?)"


def test_file_errors(tmp_path: Path) -> None:
    missing = tmp_path / "none.yaml"
    with pytest.raises(ConfigError) as info:
        load_controller_config(missing)
    assert str(info.value) == f"{missing}: {NO_SUCH_FILE}"
    bad = tmp_path / "bad.yaml"
    bad.write_text("units: linear\nweights: [[1, 2]\nbias: 3\n", encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_controller_config(bad)
    assert str(info.value).startswith(f"{bad}: {NOT_YAML} (line ")
    scalar = tmp_path / "scalar.yaml"
    scalar.write_text("linear\n", encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_controller_config(scalar)
    assert info.value.problem == "expected a mapping at the top level, got string"


def test_error_names_file_and_field(tmp_path: Path) -> None:
    path = tmp_path / "c.yaml"
    path.write_text("units: linear\nweights: [[0, 0, 0, 0], [0, 0, 0]]\n", encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_controller_config(str(path))
    assert str(info.value) == f"{path}: weights[1]: expected 4 values (one per input), got 3"


def full_controller() -> ControllerConfig:
    """A controller that uses every field."""
    return load_controller_config(
        {
            "name": "trained",
            "description": "Widrow-Hoff, 2000 pairs\nsecond line",
            "units": "threshold",
            "inputs": ["a", "b"],
            "recurrent": True,
            "weights": [[0.1, 0.0, 1e-20, -3.0, 0.0, 2.0], [1 / 3, 2.5, 0.0, 0.0, 0.0, 7.0]] * 2,
            "bias": [0.5, -0.25, 0.0, 1.0],
            "mask": [[1, 0, 1, 1, 1, 1], [1, 1, 0, 1, 0, 1]] * 2,
            "motors": [[1, -1, 0, 0], [0, 0, 1, -1]],
        }
    )


def test_round_trip(tmp_path: Path) -> None:
    for cfg in (full_controller(), load_controller_config(base())):
        path = tmp_path / "out" / "c.yaml"
        dump_controller_config(cfg, path)
        assert load_controller_config(path) == cfg


def test_dump_format(tmp_path: Path) -> None:
    path = tmp_path / "c.yaml"
    dump_controller_config(full_controller(), str(path))
    text = path.read_text(encoding="utf-8")
    lines = text.splitlines()
    assert lines[0] == "schema_version: 1"
    assert "inputs: [a, b]" in lines
    assert "  - [0.1, 0.0, 1.0e-20, -3.0, 0.0, 2.0]" in lines
    assert "  - [true, false, true, true, true, true]" in lines
    assert "  - [1.0, -1.0, 0.0, 0.0]" in lines
    assert "description: |-" in lines
    data = yaml.safe_load(text)
    assert list(data) == [
        "schema_version",
        "name",
        "description",
        "units",
        "inputs",
        "recurrent",
        "weights",
        "bias",
        "mask",
        "motors",
    ]


def test_dump_omits_unset_optionals(tmp_path: Path) -> None:
    path = tmp_path / "c.yaml"
    dump_controller_config(load_controller_config(base()), path)
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    assert set(data) == {"schema_version", "units", "inputs", "recurrent", "weights"}


def test_dump_is_atomic_and_overwrites(tmp_path: Path) -> None:
    path = tmp_path / "c.yaml"
    path.write_text("old", encoding="utf-8")
    path.chmod(0o600)
    cfg = full_controller()
    dump_controller_config(cfg, path)
    assert load_controller_config(path) == cfg
    assert path.stat().st_mode & 0o777 == 0o600
    assert [p.name for p in tmp_path.iterdir()] == ["c.yaml"]
