"""The learning half of teaching: a learner, the samples it saw, and their recording.

Whatever moves the robot (the simulator in a `teaching.Lesson`, a person in the live window,
a real robot through the bridge) hands each sample to `Learning.learn`, which updates the
weights online by the rule, keeps the sample and the weights after it, and appends both to the
recording as it happens.
"""

from __future__ import annotations

import os
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from huntgather.sim.network import Network
from huntgather.sim.robot import Robot
from huntgather.teach.commands import command_table
from huntgather.teach.least_squares import RecursiveLeastSquares
from huntgather.teach.recording import RecordingWriter, make_header
from huntgather.teach.settings import (
    TeachingSettings,
    at_rest,
    obstacle_columns,
    obstacle_weights,
    target_columns,
)

F64 = NDArray[np.float64]
INITS = ("zero", "random", "network")  # where the weights start: see TeachingSettings.init


def input_names(network: Network) -> list[str]:
    """Names of every column of the weights: the sensors, then previous outputs if recurrent."""
    extra = [f"previous_V{i}" for i in range(network.n_units)] if network.recurrent else []
    return [*network.inputs, *extra]


class Learning:
    """The learning half of a teaching session: the learner, the samples, the recording.

    Whatever moves the robot (the simulator in a `Lesson`, a real robot through the bridge)
    hands each sample to `learn`, which updates the weights online, keeps the sample and the
    weights after it, and appends it to the recording.
    """

    def __init__(
        self,
        robot: Robot,
        network: Network,
        settings: TeachingSettings,
        rng: np.random.Generator,
        record: str | os.PathLike[str] | None = None,
        world_json: dict | None = None,
        seed: int | None = None,
        notes: dict | None = None,
    ) -> None:
        self.robot, self.settings, self.template = robot, settings, network
        self.rule, self.eta = settings.rule, settings.eta
        self.learner = settings.learner(network, rng)
        self._rng = rng
        self.table = command_table(robot, network.n_units)
        self.index = np.array([robot.names.index(n) for n in network.inputs])
        kinds = {sensor.name: sensor.kind for sensor in robot.config.sensors}
        #: The input columns whose readings make a sample count more (`obstacle_weight`).
        self.obstacles = obstacle_columns(kinds, input_names(network))
        self._weighted = bool(settings.obstacle_weight and self.obstacles)
        #: The target columns and their readings at the gather distance (`keep_rests`).
        self.targets, self._near = target_columns(
            {s.name: (s.kind, s.range, s.output) for s in robot.config.sensors},
            input_names(network),
        )
        if settings.keep_rests and not self.targets:
            raise ValueError(
                "keep_rests needs a target sensor that reads distance (output: proximity); "
                f"robot {robot.config.name!r} has none among the network's inputs"
            )
        self.initial = self.learner.to_network(network, name=network.name)
        self.log: dict[str, list] = {k: [] for k in ("t", "pose", "x", "cmd", "zeta", "v")}
        self.weights, self.bias = [self.initial.weights.copy()], [self.initial.bias.copy()]
        self.writer = None
        if record is not None:
            header = make_header(
                rule=settings.rule,
                eta=settings.eta,
                inputs=input_names(network),
                units=network.units,
                initial_weights=self.initial.weights,
                initial_bias=self.initial.bias,
                mask=network.mask,
                world=world_json,
                robot=robot.config.model_dump(mode="json"),
                seed=seed,
                notes={
                    **(notes or {}),
                    "motors": network.motors.tolist(),
                    "learning": settings.learning,
                },
            )
            self.writer = RecordingWriter(record, header)

    def __len__(self) -> int:
        return len(self.log["t"])

    @property
    def network(self) -> Network:
        """The network as it is now."""
        return self.learner.to_network(self.template, name=self.template.name)

    def unit_outputs(self, inputs: F64) -> F64:
        """What the units output now for these inputs (no learning)."""
        act = self.learner.coef_ @ inputs + self.learner.intercept_
        return (act > 0).astype(float) if self.template.threshold else act

    def learn(
        self,
        t: float,
        pose: F64,
        inputs: F64,
        command: str,
        zeta: F64,
        tag: str | None = None,
        round_: int = 0,
        wheels: F64 | None = None,
        extra: dict | None = None,
    ) -> None:
        """Apply the rule to one sample, keep it, and record it.

        round_ is the lesson's round the sample belongs to; wheels the graded wheel targets a
        person gave (None for a plain command), recorded beside the unit targets zeta; extra,
        more fields to record (e.g. the counts a dataset's rewards come from).
        """
        self._fit(inputs[None], zeta[None])
        v = zeta - self.learner.errors_[-1]
        w, b = self.learner.coef_.copy(), self.learner.intercept_.copy()
        for key, value in zip(self.log, (t, pose, inputs, command, zeta, v), strict=True):
            self.log[key].append(value)
        self.weights.append(w)
        self.bias.append(b)
        if self.writer is not None:
            self.writer.write(
                {
                    "i": len(self) - 1,
                    "t": t,
                    "pose": pose,
                    "x": inputs,
                    "command": command,
                    "zeta": zeta,
                    "v": v,
                    "w": w,
                    "b": b,
                    "round": int(round_),
                    **({"tag": tag} if tag else {}),
                    **({} if wheels is None else {"wheels": wheels}),
                    **(extra or {}),
                }
            )

    def _fit(self, x: F64, zeta: F64) -> None:
        """Show the learner samples in order, each counting as the settings say."""
        if self._weighted or self.settings.keep_rests:  # least-squares options (settings check)
            weight = obstacle_weights(self.settings.obstacle_weight, x, self.obstacles)
            kept = at_rest(x, zeta, self.targets, self._near) if self.settings.keep_rests else None
            cast(RecursiveLeastSquares, self.learner).partial_fit(
                x, zeta, sample_weight=weight, kept=kept
            )
        else:
            self.learner.partial_fit(x, zeta)

    def relearned(self, **changes: Any) -> Network:
        """The network this learning's samples give with other settings (e.g. keep_rests).

        The samples are what they were: for a lesson the person drove throughout, where the
        weights never moved the robot, that is exactly the lesson with those settings.
        """
        settings = TeachingSettings(**{**self.settings.model_dump(), **changes, "init": "network"})
        # from the same start (init "network" draws nothing from the generator)
        other = Learning(self.robot, self.initial, settings, np.random.default_rng(0))
        if len(self):
            other._fit(np.array(self.log["x"]), np.array(self.log["zeta"]))
        return other.learner.to_network(self.template, name=self.template.name)

    def undo(self, to: int, t: float) -> int:
        """Drop the samples from index ``to`` on and put the weights back to before them.

        The learner is made again from the initial weights and shown the samples kept, in
        order, which gives exactly the weights it had after them. The recording keeps the
        dropped samples and marks them withdrawn. Returns how many samples were dropped.
        """
        to = max(0, min(int(to), len(self)))
        dropped = len(self) - to
        if not dropped:
            return 0
        for values in self.log.values():
            del values[to:]
        del self.weights[to + 1 :]
        del self.bias[to + 1 :]
        start = self.settings.model_copy(update={"init": "network"})
        self.learner = start.learner(self.initial, self._rng)
        if to:
            self._fit(np.array(self.log["x"]), np.array(self.log["zeta"]))
        if self.writer is not None:
            self.writer.undo(to, t)
        return dropped

    def close(self) -> None:
        """Finish the recording, if any."""
        if self.writer is not None:
            self.writer.close()
