"""Re-learning from recordings without the simulator.

One demonstration (or several, one after another) can then be compared across rules, learning
rates and numbers of passes (and checked: one recording, with the same rule and rate, in one
pass, gives the same weights).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from huntgather.config.limits import check
from huntgather.sim.network import Network
from huntgather.teach.least_squares import RecursiveLeastSquares
from huntgather.teach.recording import Recording
from huntgather.teach.rules import RULES, check_eta, check_rule, make_learner
from huntgather.teach.settings import (
    OPTIONS,
    TeachingSettings,
    at_rest,
    obstacle_columns,
    obstacle_weights,
    target_columns,
)

__all__ = ["Replay", "check_alike", "new_changes", "replay", "template"]

F64 = NDArray[np.float64]


@dataclass
class Replay:
    """The result of re-learning a recording.

    Attributes:
        network: the network after the last sample.
        errors: zeta - V before each update, (n, units).
        weights, bias: after 0..n updates, (n + 1, units, columns) and (n + 1, units).
    """

    network: Network
    errors: F64
    weights: F64
    bias: F64


def template(recording: Recording, rule: str) -> Network:
    """The recorded network's shape, with the unit type the rule trains and its first weights."""
    h = recording.header
    units = RULES[rule][0] if rule in RULES else h["units"]
    motors = (h.get("notes") or {}).get("motors")
    weights = np.array(h["initial_weights"], dtype=float)
    n_units = weights.shape[0]
    sensors = [n for n in h["inputs"] if not n.startswith("previous_V")]
    return Network(
        units=units,
        inputs=sensors,
        weights=weights,
        bias=np.array(h["initial_bias"], dtype=float),
        mask=None if h.get("mask") is None else np.array(h["mask"], dtype=bool),
        motors=None if motors is None else np.array(motors, dtype=float),
        recurrent=len(h["inputs"]) > len(sensors),
        name=f"replayed-{rule}" if n_units else None,
    )


def _shape(recording: Recording) -> dict[str, object]:
    """What recordings must share to be learned one after another.

    The rule, the unit type, the inputs, the number of units, the mask and the motors.
    """
    h = recording.header
    return {
        "rule": h["rule"],
        "units": h["units"],
        "inputs": list(h["inputs"]),
        "number of units": len(h["initial_weights"]),
        "mask": h.get("mask"),
        "motors": (h.get("notes") or {}).get("motors"),
    }


def check_alike(recordings: Sequence[Recording], names: Sequence[str] | None = None) -> None:
    """Refuse recordings that cannot be learned one after another by one network.

    Args:
        recordings: loaded recordings, at least one.
        names: what to call each in a message (default: "recording 1", "recording 2", ...).

    Raises:
        ValueError: one line naming the first recording that differs from the first one, and
            in what (`_shape`).
    """
    if not recordings:
        raise ValueError("no recordings to replay")
    names = names or [f"recording {k + 1}" for k in range(len(recordings))]
    first = _shape(recordings[0])
    for name, rec in zip(names[1:], recordings[1:], strict=True):
        for key, value in _shape(rec).items():
            if value != first[key]:
                raise ValueError(
                    f"{name}: {key} {value!r} differs from {names[0]}'s {first[key]!r}; "
                    "recordings replayed together must share their rule, units and inputs"
                )


def replay(
    recording: Recording | Sequence[Recording],
    rule: str | None = None,
    eta: float | None = None,
    passes: int = 1,
    changes: Mapping[str, Any] | None = None,
) -> Replay:
    """Apply a rule online to recordings' samples, in order, from the first's initial weights.

    Args:
        recording: a loaded teaching recording, or several (`check_alike`), learned one after
            another: their samples in order, as if one session.
        rule: "widrow-hoff", "perceptron" or "perceptron-literal"; default: the recorded one.
        eta: learning rate (> 0); default: the (first) recorded one.
        passes: how many times to go through all the samples (epochs), in the same order each
            time; the session itself made one.
        changes: learning options to use instead of the recorded ones (average, pocket,
            learning_rate, power_t; for least squares obstacle_weight and keep_rests), to see
            what the same samples teach with them.

    The (first) recording's learning options (average, pocket, learning_rate, power_t; its
    notes["learning"]) are used too, so that the recorded rule and η give the recorded weights;
    so are its obstacle_weight and keep_rests when the rule is least squares (the one rule that
    has them).
    """
    recordings = [recording] if isinstance(recording, Recording) else list(recording)
    check_alike(recordings)
    recording = recordings[0]
    rule = recording.header["rule"] if rule is None else rule
    eta = float(recording.header["eta"]) if eta is None else eta
    check_rule(rule)
    check_eta(eta)
    if isinstance(passes, bool) or not isinstance(passes, int) or passes < 1:
        raise ValueError(f"passes must be a whole number >= 1, got {passes!r}")
    start = template(recording, rule)
    recorded = (recording.header.get("notes") or {}).get("learning") or {}
    recorded = {**recorded, **_changes(rule, eta, changes or {})}
    options = {k: v for k, v in recorded.items() if k in OPTIONS}
    if not rule.startswith("perceptron"):
        options.pop("pocket", None)
    learner = make_learner(rule, start, eta=eta, init="network", **options)
    weights, bias = [start.weights.copy()], [start.bias.copy()]
    x = np.concatenate([rec.x for rec in recordings]) if len(recordings) > 1 else recording.x
    z = np.concatenate([rec.zeta for rec in recordings]) if len(recordings) > 1 else recording.zeta
    xs, zs = np.tile(x, (passes, 1)), np.tile(z, (passes, 1))
    counts = _sample_weights(recording, rule, recorded, xs)
    kept = _kept(recording, rule, recorded, xs, zs)
    for k, (x, z) in enumerate(zip(xs, zs, strict=True)):
        if counts is not None or kept is not None:  # least squares only (_sample_weights)
            cast(RecursiveLeastSquares, learner).partial_fit(
                x[None],
                z[None],
                sample_weight=None if counts is None else counts[k : k + 1],
                kept=None if kept is None else kept[k : k + 1],
            )
        else:
            learner.partial_fit(x[None], z[None])
        weights.append(learner.coef_.copy())
        bias.append(learner.intercept_.copy())
    return Replay(
        network=learner.to_network(start, name=start.name),
        errors=np.asarray(learner.errors_),
        weights=np.array(weights),
        bias=np.array(bias),
    )


def new_changes(recording: Recording, changes: Mapping[str, Any]) -> dict[str, Any]:
    """The changes that differ from what the recording was taught with.

    An option the recording does not name was taught at `TeachingSettings`' default; a change
    to the same value (``--no-keep-rests`` of a lesson taught without it) changes nothing, and
    leaves `replay` able to check the recorded weights exactly.
    """
    recorded = (recording.header.get("notes") or {}).get("learning") or {}
    fields = TeachingSettings.model_fields
    return {
        key: value
        for key, value in changes.items()
        if recorded.get(key, fields[key].default if key in fields else None) != value
    }


#: What `replay`'s changes may set: the learners' options and least squares' two.
CHANGES = (*OPTIONS, "obstacle_weight", "keep_rests")


def _changes(rule: str, eta: float, changes: Mapping[str, Any]) -> dict[str, Any]:
    """The changes to the recorded options, checked against the rule by `TeachingSettings`.

    The settings object is the one place that judges which options a rule has and what values
    they take; replay only limits the changes to what re-learning can change.
    """
    unknown = sorted(set(changes) - set(CHANGES))
    if unknown:
        raise ValueError(f"replay changes no {unknown[0]!r}; it changes {', '.join(CHANGES)}")
    TeachingSettings(rule=rule, eta=float(eta), **changes)
    return dict(changes)


def _sensors(recording: Recording) -> list[dict]:
    robot = recording.header.get("robot") or {}
    return [s for s in robot.get("sensors") or [] if isinstance(s, dict)]


def _kept(
    recording: Recording, rule: str, recorded: dict, x: F64, z: F64
) -> NDArray[np.bool_] | None:
    """Which samples re-learning keeps (the recorded keep_rests: the person's rests at a ball).

    Least squares only; None when the recording kept none.
    """
    if rule != "least-squares" or recorded.get("keep_rests") is not True:
        return None
    sensors = {
        str(s.get("name")): (
            str(s.get("kind")),
            check("sensor_range", s.get("range", 1.0), "header.robot.sensors.range"),
            str(s.get("output", "proximity")),
        )
        for s in _sensors(recording)
    }
    columns, near = target_columns(sensors, recording.header["inputs"])
    return at_rest(x, z, columns, near)


def _sample_weights(recording: Recording, rule: str, recorded: dict, x: F64) -> F64 | None:
    """How much each sample counts in re-learning: the recorded obstacle_weight.

    Least squares only (the one rule that has it); None when every sample counts the same.
    """
    if rule != "least-squares" or not recorded.get("obstacle_weight"):
        return None
    weight = check("obstacle_weight", recorded["obstacle_weight"], "notes.learning.obstacle_weight")
    kinds = {str(s.get("name")): str(s.get("kind")) for s in _sensors(recording)}
    return obstacle_weights(weight, x, obstacle_columns(kinds, recording.header["inputs"]))
