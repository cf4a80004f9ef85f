"""Several controllers on the same random worlds, compared world by world.

Every controller runs the same arenas (seeds K .. K+N−1, each exactly the evaluation
``evaluate_controller`` gives it alone), so the comparison is paired: for each controller after
the first (the baseline), the differences from the baseline on each world that both could run
are summarised with a Student-t interval. A paired interval is much narrower than the two
controllers' own intervals side by side, since the worlds' own difficulty cancels out.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from huntgather.evaluate.arena import RANDOM_OBSTACLES, RANDOM_TARGETS
from huntgather.evaluate.evaluation import (
    EVALUATION_SCHEMA_VERSION,
    Evaluation,
    MetricSummary,
    evaluate_controller,
    interval_record,
    write_json,
)
from huntgather.sim.network import Network
from huntgather.sim.robot import Robot
from huntgather.version import __version__

__all__ = ["COMPARED", "Comparison", "compare_controllers", "paired_values"]

#: The metrics a comparison sets side by side (and pairs by world).
COMPARED = ("gathered_per_minute", "collisions_per_minute")


def paired_values(base: Evaluation, other: Evaluation, name: str) -> list[tuple[int, float, float]]:
    """(seed, baseline's value, other's value) of one metric on each world both have it for."""

    def by_seed(evaluation: Evaluation) -> dict[int, float]:
        return {
            row["seed"]: float(row["metrics"][name])
            for row in evaluation.rows
            if row["metrics"] is not None and row["metrics"][name] is not None
        }

    a, b = by_seed(base), by_seed(other)
    return [(seed, a[seed], b[seed]) for seed in a if seed in b]


@dataclass
class Comparison:
    """Several controllers evaluated on the same worlds, paired by world.

    Each controller's evaluation, by label (the first is the baseline), and for each other one
    the summary of its paired differences from the baseline, by metric (COMPARED).
    """

    evaluations: dict[str, Evaluation]
    paired: dict[str, dict[str, MetricSummary]]

    @property
    def baseline(self) -> str:
        """The label of the controller the others are compared with."""
        return next(iter(self.evaluations))

    @property
    def settings(self) -> dict[str, Any]:
        """The settings the evaluations share (the baseline's, without its controller)."""
        shared = dict(self.evaluations[self.baseline].settings)
        shared.pop("controller", None)
        return shared

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready record of the comparison.

        Versions, shared settings, every evaluation (as ``eval --json`` writes one) and the
        paired differences.
        """
        return {
            "schema_version": EVALUATION_SCHEMA_VERSION,
            "huntgather_version": __version__,
            "seed": self.settings["seed"],
            "settings": self.settings,
            "interval": interval_record(self.settings["level"]),
            "baseline": self.baseline,
            "controllers": {k: v.to_dict() for k, v in self.evaluations.items()},
            "paired": {
                label: {name: asdict(s) for name, s in summaries.items()}
                for label, summaries in self.paired.items()
            },
        }

    def save_json(self, path: str | os.PathLike[str]) -> Path:
        """Write ``to_dict()`` atomically."""
        return write_json(path, self.to_dict())


def compare_controllers(
    controllers: Mapping[str, Network],
    robot: Robot,
    worlds: int,
    seconds: float,
    seed: int = 0,
    obstacles: int = RANDOM_OBSTACLES,
    targets: int = RANDOM_TARGETS,
    jobs: int = 1,
    level: float = 0.95,
    progress: Callable[[int], None] | None = None,
) -> Comparison:
    """Evaluate each controller on the same worlds and pair the results by world.

    Args:
        controllers: networks by label, at least one; the first is the baseline.
        robot: the robot every controller drives.
        worlds: how many random worlds each controller is evaluated on (the same for all).
        seconds: simulated seconds of every run.
        seed: the first world's seed; world i is laid out from seed + i.
        obstacles: random disc obstacles per world.
        targets: targets per world.
        jobs: worker processes for the runs.
        level: the confidence level of the intervals.
        progress: called with the number of runs finished, over all controllers.
    """
    if not controllers:
        raise ValueError("a comparison needs at least one controller")
    evaluations: dict[str, Evaluation] = {}
    for k, (label, net) in enumerate(controllers.items()):

        def done(n: int, before: int = k * worlds) -> None:
            if progress is not None:
                progress(before + n)

        evaluations[label] = evaluate_controller(
            net, robot, worlds, seconds, seed, obstacles, targets, jobs, level=level,
            progress=done,
        )  # fmt: skip
    base = next(iter(evaluations.values()))
    paired = {
        label: {
            name: MetricSummary.of([b - a for _, a, b in paired_values(base, other, name)], level)
            for name in COMPARED
        }
        for label, other in list(evaluations.items())[1:]
    }
    return Comparison(evaluations, paired)
