"""Hand-wired controllers (paper §3.1) and the names users load them by.

Inputs are the default sensors [obstacle_left, obstacle_right, target_left, target_right];
unit 0 drives the left motor and unit 1 the right one (M = identity) unless said otherwise.
The paper prints no weights; these reproduce the behaviour it describes, and the tests in
tests/sim/test_presets.py measure that behaviour.
"""

from __future__ import annotations

import difflib
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from huntgather.config import ConfigError, load_controller_config
from huntgather.sim.network import Network

INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
UNKNOWN_PRESET = "unknown preset or controller file {name!r}"

#: Fig 2a: rows are the left and right motor units, columns the four default inputs.
FIG2_WEIGHTS = [[0.0, -1.0, -1.05, 0.0], [-1.2, 0.0, 0.0, -1.05]]
#: Fig 4b: stronger inhibitory target connections plus crossed excitatory ones.
FIG4B_WEIGHTS = [[0.0, -1.0, -3.0, 1.9], [-1.2, 0.0, 1.9, -3.0]]
#: The real robot's vision outputs (robots/corgi.yaml), the inputs of the Fig 7 networks.
CORGI_INPUTS = ["obstacle_left", "obstacle_right", "ball_left", "ball_right"]
#: Fig 7: units [left forward, left reverse, right forward, right reverse] drive two motors.
CORGI_MOTORS = [[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0]]
#: A hand-wired Fig 7 network: forward units on (bias 0.5) unless an obstacle on the other
#: side (-2) or a ball on their own side (-1) turns them off; a reverse unit (bias -0.5)
#: comes on with an obstacle on the other side (+1). One obstacle output spins the robot
#: away (inner wheel reversed), both back it up; a ball on one side turns it that way, on
#: both halts it.
CORGI_HANDWIRED = [
    [0.0, -2.0, -1.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [-2.0, 0.0, 0.0, -1.0],
    [1.0, 0.0, 0.0, 0.0],
]


def _net(
    name: str, description: str, units: str, weights: ArrayLike, bias: ArrayLike, **kw: Any
) -> Network:
    return Network(
        units=units,
        inputs=kw.pop("inputs", INPUTS),
        weights=np.array(weights, dtype=float),
        bias=np.array(bias, dtype=float),
        name=name,
        description=description,
        **kw,
    )


def _braitenberg(name: str, description: str, crossed: bool, sign: float, bias: float) -> Network:
    """One of the four wirings of paper Fig 1, on the two target sensors as the stimulus."""
    gain = 1.1 if sign < 0 else 0.8
    same, other = (0.0, gain) if crossed else (gain, 0.0)
    w = sign * np.array([[same, other], [other, same]])
    return _net(name, description, "linear", w, [bias, bias], inputs=INPUTS[2:])


def _presets() -> dict[str, Network]:
    nets = [
        _braitenberg(
            "fear",
            "Fig 1, uncrossed excitatory: speeds up and turns away from the "
            "stimulus (w_same = +0.8, bias 0.2)",
            False,
            1.0,
            0.2,
        ),
        _braitenberg(
            "aggression",
            "Fig 1, crossed excitatory: turns towards the stimulus and "
            "accelerates into it (w_cross = +0.8, bias 0.2)",
            True,
            1.0,
            0.2,
        ),
        _braitenberg(
            "love",
            "Fig 1, uncrossed inhibitory: turns towards the stimulus and comes "
            "to rest facing it (w_same = -1.1, bias 1.0)",
            False,
            -1.0,
            1.0,
        ),
        _braitenberg(
            "explorer",
            "Fig 1, crossed inhibitory: slows near the stimulus, turns away "
            "and speeds off (w_cross = -1.1, bias 1.0)",
            True,
            -1.0,
            1.0,
        ),
        _net(
            "paper-fig2",
            "Fig 2a, linear hunt and gather: uncrossed inhibitory targets (-1.05), "
            "crossed inhibitory obstacles, stronger to the right motor (-1.2 vs -1.0): "
            "right-handed",
            "linear",
            FIG2_WEIGHTS,
            [1.0, 1.0],
        ),
        _net(
            "paper-fig4a",
            "Fig 4a, the Fig 2a weights on threshold units: the target response "
            "is too weak, so it turns towards targets but drives on through",
            "threshold",
            FIG2_WEIGHTS,
            [1.0, 1.0],
        ),
        _net(
            "paper-fig4b",
            "Fig 4b, threshold units with stronger inhibitory (-3.0) and added "
            "crossed excitatory (+1.9) target connections: turns to targets and stops",
            "threshold",
            FIG4B_WEIGHTS,
            [1.0, 1.0],
        ),
        _net(
            "recurrent-explorer",
            "§3.1.2 'further experiments': Fig 4b plus a third unit fed "
            "back the motor units' previous outputs; it fires when both motors stopped away from "
            "a close target and drives the left wheel, so dead stops become right turns; covers "
            "more of the arena",
            "threshold",
            [
                [*FIG4B_WEIGHTS[0], 0.0, 0.0, 0.0],
                [*FIG4B_WEIGHTS[1], 0.0, 0.0, 0.0],
                [0.0, 0.0, -2.0, -2.0, -4.0, -4.0, 0.0],
            ],
            [1.0, 1.0, 3.9],
            recurrent=True,
            motors=[[1.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
        ),
        _net(
            "corgi-fig7",
            "Fig 7, the real robot CORGI: four threshold units (forward and reverse for each "
            "motor) on the four vision outputs, zero weights, ready to be taught with the "
            "Perceptron rule; motors [[1, -1, 0, 0], [0, 0, 1, -1]] are fixed",
            "threshold",
            np.zeros((4, 4)),
            np.zeros(4),
            inputs=CORGI_INPUTS,
            motors=CORGI_MOTORS,
        ),
        _net(
            "corgi-handwired",
            "Fig 7 hand-wired (§4 'initial investigations'): an obstacle on one side spins "
            "CORGI away with the inner wheel reversed, on both it backs up; a ball on one side "
            "turns it that way, on both it halts",
            "threshold",
            CORGI_HANDWIRED,
            [0.5, -0.5, 0.5, -0.5],
            inputs=CORGI_INPUTS,
            motors=CORGI_MOTORS,
        ),
    ]
    presets: dict[str, Network] = {}
    for net in nets:
        assert net.name is not None  # _net names every preset
        presets[net.name] = net
    return presets


PRESETS: dict[str, Network] = _presets()


def preset_names() -> list[str]:
    """Names of the hand-wired presets, in listing order."""
    return list(PRESETS)


def load_controller(source: str | os.PathLike[str] | Mapping[str, Any] | Network) -> Network:
    """A network from a preset name, a controller file or a mapping (SPEC public surface)."""
    if isinstance(source, Network):
        return source.copy()
    if isinstance(source, str):
        if source in PRESETS:
            return PRESETS[source].copy()
        if not source.endswith((".yaml", ".yml")) and not Path(source).exists():
            close = difflib.get_close_matches(source, PRESETS, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ConfigError(source, "", UNKNOWN_PRESET.format(name=source) + hint)
    return Network.from_config(load_controller_config(source))
