"""Single-layer networks (SPEC "Neural controllers"): outputs by hand, recurrence, motor matrix,
the controller-file round trip, and shape errors."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from huntgather import PRESETS, Network, load_controller
from huntgather.config import dump_controller_config
from huntgather.sim.network import heaviside

INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]


def test_linear_outputs_by_hand():
    net = Network("linear", INPUTS, [[0.5, -1.0, 0.0, 2.0], [0.0, 0.25, -3.0, 1.0]], [1.0, -0.5])
    x = [0.2, 0.4, 0.1, 0.3]
    # unit 0: 0.1 - 0.4 + 0 + 0.6 + 1.0 = 1.3; unit 1: 0 + 0.1 - 0.3 + 0.3 - 0.5 = -0.4
    np.testing.assert_allclose(net.outputs(x), [1.3, -0.4], rtol=0, atol=1e-15)
    # batches of inputs give a row per input vector
    xs = np.array([x, [0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 1.0, 1.0]])
    np.testing.assert_allclose(
        net.outputs(xs), [[1.3, -0.4], [1.0, -0.5], [2.5, -2.25]], rtol=0, atol=1e-15
    )


def test_threshold_is_one_only_above_zero():
    net = Network("threshold", INPUTS, [[1.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0]], [-0.5, 0.25])
    assert net.threshold
    np.testing.assert_array_equal(net.outputs([0.5, 0.25, 0, 0]), [0.0, 0.0])  # exactly 0 -> 0
    np.testing.assert_array_equal(net.outputs([0.75, 0.0, 0, 0]), [1.0, 1.0])
    np.testing.assert_array_equal(net.outputs([0.25, 0.5, 0, 0]), [0.0, 0.0])
    np.testing.assert_array_equal(net.outputs([0.5 + 1e-12, 0.25 - 1e-12, 0, 0]), [1.0, 1.0])
    np.testing.assert_array_equal(
        heaviside(np.array([-1.0, -0.0, 0.0, 1e-300, 2.0])), [0, 0, 0, 1, 1]
    )


@given(
    hnp.arrays(np.float64, (3, 5), elements=st.floats(-3, 3)),
    hnp.arrays(np.float64, (3,), elements=st.floats(-3, 3)),
    hnp.arrays(np.float64, (5,), elements=st.floats(0, 1)),
)
def test_outputs_match_the_sum_by_hand(w, b, x):
    names = [f"s{i}" for i in range(5)]
    linear = Network("linear", names, w, b, motors=np.ones((2, 3)))
    threshold = Network("threshold", names, w, b, motors=np.ones((2, 3)))
    for i in range(3):
        act = sum(float(w[i, j]) * float(x[j]) for j in range(5)) + float(b[i])
        assert linear.outputs(x)[i] == pytest.approx(act, abs=1e-12)
        if abs(act) > 1e-12:
            assert threshold.outputs(x)[i] == (1.0 if act > 0 else 0.0)


def test_recurrent_inputs():
    # weights: 4 sensor columns, then one column per unit's previous output
    w = [[1.0, 0.0, 0.0, 0.0, 0.5, -2.0], [0.0, 1.0, 0.0, 0.0, 0.0, 3.0]]
    net = Network("linear", INPUTS, w, [0.1, -0.1], recurrent=True)
    x = [0.2, 0.3, 0.0, 0.0]
    # no previous outputs: as if they were zero
    np.testing.assert_allclose(net.outputs(x), [0.3, 0.2], atol=1e-15)
    np.testing.assert_allclose(net.outputs(x, previous=np.zeros(2)), [0.3, 0.2], atol=1e-15)
    # previous = [1, 0.5]: unit 0 += 0.5 - 1.0, unit 1 += 1.5
    np.testing.assert_allclose(net.outputs(x, previous=[1.0, 0.5]), [-0.2, 1.7], atol=1e-15)
    # threshold units feeding back: hysteresis
    t = Network(
        "threshold", INPUTS, [[1.0, 0, 0, 0, 1.0]], [-0.5], recurrent=True, motors=[[1.0], [1.0]]
    )
    assert t.outputs([0.4, 0, 0, 0], previous=[0.0])[0] == 0.0
    assert t.outputs([0.4, 0, 0, 0], previous=[1.0])[0] == 1.0
    with pytest.raises(ValueError):
        Network("linear", INPUTS, [[1.0, 0, 0, 0]] * 2, [0, 0], recurrent=True)


def test_motor_matrix():
    # the real robot (paper Fig 7): forward and reverse threshold units per motor
    m = [[1, -1, 0, 0], [0, 0, 1, -1]]
    net = Network("threshold", INPUTS, np.zeros((4, 4)), [1.0, -1.0, -1.0, 1.0], motors=m)
    out = net.outputs([0, 0, 0, 0])
    np.testing.assert_array_equal(out, [1, 0, 0, 1])
    np.testing.assert_array_equal(net.motor_values(out), [1.0, -1.0])  # left forward, right back
    np.testing.assert_array_equal(net.motor_values([[1, 1, 0, 0], [0, 1, 1, 0]]), [[0, 0], [-1, 1]])
    # default: one unit per motor, identity
    ident = Network("linear", INPUTS, np.zeros((2, 4)), [0.3, 0.7])
    np.testing.assert_array_equal(ident.motors, np.eye(2))
    np.testing.assert_allclose(ident.motor_values(ident.outputs(np.zeros(4))), [0.3, 0.7])


def test_shape_errors():
    w = np.zeros((2, 4))
    with pytest.raises(ValueError, match="mask"):
        Network("linear", INPUTS, w, [0, 0], mask=np.ones((2, 3), dtype=bool))
    with pytest.raises(ValueError, match="mask"):
        Network("linear", INPUTS, w, [0, 0], mask=np.ones((4, 2), dtype=bool))
    with pytest.raises(ValueError):
        Network("linear", INPUTS, np.zeros((2, 3)), [0, 0])
    with pytest.raises(ValueError):
        Network("linear", INPUTS, w, [0, 0, 0])
    with pytest.raises(ValueError):
        Network("linear", INPUTS, w, [0, 0], motors=np.eye(3))
    net = Network("linear", INPUTS, w, [0, 0])
    with pytest.raises(ValueError, match="4 inputs"):
        net.outputs([0.0, 0.0, 0.0])
    np.testing.assert_array_equal(net.mask, np.ones((2, 4), dtype=bool))


def test_copy_is_deep():
    net = Network("linear", INPUTS, [[0.0, -1.5, -1.1, 0.0], [-2.0, 0.0, 0.0, -1.1]], [1.0, 1.0])
    other = net.copy()
    other.weights[0, 0] = 99.0
    other.bias[0] = 99.0
    other.mask[0, 0] = False
    other.inputs.append("x")
    assert net.weights[0, 0] == 0.0 and net.bias[0] == 1.0 and net.mask[0, 0]
    assert len(net.inputs) == 4
    # presets are handed out as copies
    for name, preset in PRESETS.items():
        before = preset.weights.copy()
        loaded = load_controller(name)
        loaded.weights[:] = 12345.0
        assert np.array_equal(PRESETS[name].weights, before)


def _same(a: Network, b: Network) -> None:
    assert a.units == b.units
    assert list(a.inputs) == list(b.inputs)
    assert a.recurrent == b.recurrent
    assert a.name == b.name and a.description == b.description
    for field in ("weights", "bias", "mask", "motors"):
        x, y = getattr(a, field), getattr(b, field)
        assert x.shape == y.shape
        assert np.array_equal(x, y), field  # bit for bit


@pytest.mark.parametrize(
    "net",
    [
        Network(
            "linear",
            INPUTS,
            [[0.1, -0.7, 1 / 3, 0.0], [-0.9, 1e-17, 0.0, -1.2]],
            [1.0, 1.0],
            name="lin",
            description="a\nmulti-line description",
        ),
        Network(
            "threshold",
            INPUTS,
            np.zeros((4, 4)),
            [1.0, -1.0, -1.0, 1.0],
            motors=[[1, -1, 0, 0], [0, 0, 1, -1]],
            name="fig7",
        ),
        Network(
            "threshold",
            INPUTS[2:],
            [[0.5, 0.0, 0.6, 0.0], [0.0, -2.0, 0.0, 0.6]],
            [0.4, 0.4],
            mask=[[True, False, True, False], [False, True, False, True]],
            recurrent=True,
            motors=[[1.0, 0.0], [0.0, 0.9]],
        ),
    ],
    ids=["linear", "two-per-motor", "recurrent-masked"],
)
def test_config_round_trip_through_a_file(net, tmp_path):
    cfg = net.to_config()
    _same(Network.from_config(cfg), net)
    path = tmp_path / "sub" / "net.yaml"
    dump_controller_config(cfg, path)
    _same(load_controller(path), net)
    _same(load_controller(str(path)), net)


@given(
    hnp.arrays(np.float64, (2, 4), elements=st.floats(-1e6, 1e6)),
    hnp.arrays(np.float64, (2,), elements=st.floats(-1e6, 1e6)),
)
def test_round_trip_is_exact_for_any_floats(w, b):
    net = Network("linear", INPUTS, w, b)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "c.yaml"
        dump_controller_config(net.to_config(), path)
        _same(load_controller(path), net)


def test_presets_round_trip(tmp_path):
    for name, net in PRESETS.items():
        path = tmp_path / f"{name}.yaml"
        dump_controller_config(net.to_config(), path)
        _same(load_controller(path), net)


def test_from_mapping_defaults():
    net = load_controller({"units": "linear", "weights": [[1, 0, 0, 0], [0, 1, 0, 0]]})
    assert net.inputs == INPUTS
    np.testing.assert_array_equal(net.bias, [0.0, 0.0])
    np.testing.assert_array_equal(net.motors, np.eye(2))
    assert net.mask.all() and not net.recurrent
    np.testing.assert_array_equal(net.outputs([0.25, 0.5, 1, 1]), [0.25, 0.5])


def test_a_weight_where_the_mask_has_no_connection_is_refused():
    with pytest.raises(ValueError, match="mask"):
        Network(
            "linear", ["a", "b"], [[1, 2], [0.5, 0]], [0, 0], mask=[[True, False], [True, True]]
        )
