"""The §5 claim, measured: is the demonstrated mapping linearly separable, and does depth help?

The paper argues that a single layer is enough because what a teacher shows is a linearly
separable mapping from sensors to motors. Here the demonstrator teaches the furnished room for
3000 samples per seed; an LP decides, unit by unit, whether any hyperplane separates the samples
(and how many samples the least-violation one still gets wrong); then a multi-layer perceptron
(scikit-learn) is fitted to the same samples, and its training accuracy and closed-loop
performance in random worlds are set beside the single-layer Perceptron's.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from sklearn.neural_network import MLPClassifier

from huntgather.envs.vector import HuntGatherVectorEnv
from huntgather.experiments.base import Progress, Section, quiet, table
from huntgather.experiments.fig5 import ROOM
from huntgather.experiments.separability import separate_units
from huntgather.experiments.taught import evaluate, random_worlds
from huntgather.sim.network import Network
from huntgather.sim.presets import INPUTS
from huntgather.sim.robot import DT, load_robot
from huntgather.sim.world import load_world
from huntgather.teach.lesson import teach
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.teachers import Demonstrator

KEY = "separable"
#: Rough seconds it takes here, so that the slowest experiments are started first.
COST = 40
TITLE = "§5 claim — is the demonstrated mapping linearly separable, and does a hidden layer help?"
PAPER = (
    "The single layer network can only learn linearly separable mappings [...] the sensor to "
    "actuator mappings required for the hunt and gather task are linearly separable, so a "
    "single layer is sufficient."
)


@dataclass(frozen=True)
class Settings:
    """Demonstrations, the multi-layer perceptron and the closed-loop worlds."""

    samples: int = 3000
    learn_hz: float = 25.0
    teaching_seeds: tuple[int, ...] = (0, 1, 2)
    hidden: tuple[int, ...] = (16,)
    worlds: int = 50
    world_seconds: float = 60.0
    first_world_seed: int = 7000
    obstacles: int = 6
    targets: int = 3


def closed_loop(model: MLPClassifier, s: Settings, seeds: list[int]) -> dict[str, float]:
    """Mean gathered and collisions per minute of a fitted classifier driving in random worlds."""
    env = HuntGatherVectorEnv(
        len(seeds),
        world=random_worlds(s.obstacles, s.targets),
        action_type="units",
        frame_skip=1,
        max_seconds=s.world_seconds,
    )
    obs, _ = env.reset(seed=seeds)
    index = [env.template.robot.names.index(n) for n in INPUTS]
    ended = np.full(len(seeds), s.world_seconds)
    for _ in range(round(s.world_seconds / DT)):
        units = model.predict(obs[:, index].astype(float))
        obs, _, terminated, truncated, _ = env.step(units)
        # env.sim: the simulator the reset above made.
        ended = np.where(terminated & (ended == s.world_seconds), env.sim.time, ended)  # type: ignore[union-attr]
        if np.all(terminated | truncated):
            break
    minutes = ended / 60.0
    return {
        "gathered_per_minute": float(np.mean(env.sim.gathered / minutes)),  # type: ignore[union-attr]
        "collisions_per_minute": float(np.mean(env.sim.collisions / minutes)),  # type: ignore[union-attr]
    }


def run(
    out_dir: Path, progress: Progress | None = None, settings: Settings = Settings()
) -> Section:
    """Teach, test separability, fit a multi-layer perceptron, and drive both."""
    say, s = quiet(progress), settings
    robot, teaching_robot = load_robot(), load_robot({"learning_rate_hz": s.learn_hz})
    room = load_world(ROOM)
    seeds = list(range(s.first_world_seed, s.first_world_seed + s.worlds))
    rows: list[list[str]] = []
    metrics: dict[str, Any] = {"seeds": {}}
    for seed in s.teaching_seeds:
        say(f"demonstration {seed}: {s.samples} samples")
        blank = Network("threshold", INPUTS, np.zeros((2, 4)), [0.0, 0.0], name="perceptron")
        session = teach(
            room,
            teaching_robot,
            blank,
            Demonstrator(teaching_robot),
            TeachingSettings(rule="perceptron", eta=0.5, init="zero"),
            s.samples,
            seed=seed,
        )
        x, zeta = session.x, session.zeta
        verdicts = separate_units(x, zeta)
        hyper = np.column_stack([(x @ v.weights + v.bias > 0) for v in verdicts]).astype(float)
        mlp = MLPClassifier(s.hidden, max_iter=3000, random_state=seed).fit(x, zeta.astype(int))
        acc = {
            "perceptron, single pass": float(
                np.mean(np.all(session.network.outputs(x) == zeta, 1))
            ),
            "best hyperplane per unit (LP)": float(np.mean(np.all(hyper == zeta, axis=1))),
            f"MLP {s.hidden}": float(np.mean(np.all(mlp.predict(x) == zeta, axis=1))),
        }
        say(f"demonstration {seed}: closed loop in {s.worlds} worlds")
        perceptron = evaluate(
            [session.network], random_worlds(s.obstacles, s.targets), robot, s.world_seconds, seeds
        )[0]
        deep = closed_loop(mlp, s, seeds)
        for unit, v in zip(("left", "right"), verdicts, strict=True):
            rows.append(
                [
                    f"{seed}",
                    unit,
                    "yes" if v.separable else "no",
                    f"{v.wrong} of {v.samples}",
                    f"{v.conflicts}",
                ]
            )
        metrics["seeds"][str(seed)] = {
            "separable": [v.separable for v in verdicts],
            "wrong": [v.wrong for v in verdicts],
            "distinct_samples": [v.samples for v in verdicts],
            "conflicts": [v.conflicts for v in verdicts],
            "training_accuracy": acc,
            "closed_loop": {"perceptron": perceptron, f"MLP {s.hidden}": deep},
        }
    return Section(KEY, TITLE, PAPER, _body(s, rows, metrics, seeds), [], metrics)


def _body(s: Settings, rows: list, metrics: dict, seeds: list[int]) -> str:
    acc_rows, loop_rows = [], []
    for seed, m in metrics["seeds"].items():
        acc_rows.append([seed, *(f"{v:.1%}" for v in m["training_accuracy"].values())])
        for name, sc in m["closed_loop"].items():
            loop_rows.append(
                [
                    seed,
                    name,
                    f"{sc['gathered_per_minute']:.2f}",
                    f"{sc['collisions_per_minute']:.2f}",
                ]
            )
    heads = list(next(iter(metrics["seeds"].values()))["training_accuracy"])
    return "\n".join(
        [
            f"The demonstrator taught the furnished room for {s.samples} samples at "
            f"{s.learn_hz:g} Hz (teaching seeds {', '.join(map(str, s.teaching_seeds))}), "
            "two threshold units learning with the Perceptron rule at η = 0.5 from zero. For "
            "each unit an LP looked for a hyperplane with every sample on its side; where "
            "none exists it found the one of least total violation (the hinge loss), and the "
            "table counts the samples that one puts on the wrong side.",
            "",
            table(
                [
                    "demonstration",
                    "unit",
                    "separable",
                    "samples the LP's hyperplane gets wrong",
                    "inputs shown with both targets",
                ],
                rows,
            ),
            "",
            "Training accuracy (share of samples with both units right):",
            "",
            table(["demonstration", *heads], acc_rows),
            "",
            f"Closed loop, {s.worlds} random worlds ({s.obstacles} obstacles, {s.targets} "
            f"targets, seeds {seeds[0]}–{seeds[-1]}, {s.world_seconds:.0f} s each):",
            "",
            table(["demonstration", "controller", "gathered/min", "collisions/min"], loop_rows),
        ]
    )
