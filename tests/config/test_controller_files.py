"""The controller files shipped for users to copy are the presets, written out."""

from pathlib import Path

import numpy as np
import pytest

import huntgather as hg

FILES = Path(__file__).resolve().parents[2] / "controllers"


@pytest.mark.parametrize("name", hg.preset_names())
def test_each_preset_has_an_equal_controller_file(name):
    from_file = hg.load_controller(FILES / f"{name}.yaml")
    preset = hg.load_controller(name)
    np.testing.assert_array_equal(from_file.weights, preset.weights)
    np.testing.assert_array_equal(from_file.bias, preset.bias)
    np.testing.assert_array_equal(from_file.motors, preset.motors)
    assert (from_file.units, from_file.recurrent, from_file.inputs) == (
        preset.units,
        preset.recurrent,
        preset.inputs,
    )
