"""At scale: every preset and the taught controllers on the same 10,000 worlds.

It also counts Fig 3's failure frequencies over 10,000 worlds of each layout family.

The paper rests each claim on a few screen dumps; the compiled engine runs ten thousand worlds
in seconds, so the same comparisons can be made with intervals narrow enough to rank the
controllers.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from huntgather.evaluate.intervals import confidence_interval, wilson_interval
from huntgather.experiments import fig3
from huntgather.experiments.analysis import FAILURES, classify
from huntgather.experiments.base import Progress, Section, quiet, table
from huntgather.experiments.fig5 import ROOM, room
from huntgather.experiments.taught import random_worlds
from huntgather.sim.network import Network
from huntgather.sim.presets import INPUTS, load_controller, preset_names
from huntgather.sim.robot import load_robot
from huntgather.sim.runner import run_batch
from huntgather.sim.world import load_world
from huntgather.teach.lesson import teach
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.tapping import (
    LESSON_ETA,
    LESSON_HZ,
    LESSON_ROUNDS,
    TappingDemonstrator,
    taught_blank,
)
from huntgather.teach.teachers import Demonstrator

KEY = "scale"
#: Rough seconds it takes here, so that the slowest experiments are started first.
COST = 160
TITLE = "At scale — every preset and the taught controllers on 10,000 worlds; Fig 3 counted"
PAPER = (
    "Figure 3 shows some of the failure modes of the robot [...] These failures occur when the "
    "robot [...] (a, c) does not explore, (b) stops short with an obstacle in the way, (d) "
    "collides when a target is close to an obstacle."
)
METRICS = ("gathered_per_minute", "collisions_per_minute", "coverage", "longest_stall")


@dataclass(frozen=True)
class Settings:
    """How many worlds, how long, and in chunks of how many."""

    worlds: int = 10_000
    seconds: float = 60.0
    first_seed: int = 20_000
    obstacles: int = 6
    targets: int = 3
    chunk: int = 2_000
    fig3_worlds: int = 10_000
    fig3_first_seed: int = 40_000


def _mean_ci(values: np.ndarray) -> tuple[float, float]:
    """Mean and the half-width of its Student-t 95 % interval."""
    low, high = confidence_interval(values)
    return float(np.mean(values)), (high - low) / 2


def _score(net: Network, s: Settings, seeds: list[int]) -> dict[str, tuple[float, float]]:
    world, robot = random_worlds(s.obstacles, s.targets), load_robot()
    rows: dict[str, list[float]] = {m: [] for m in METRICS}
    for i in range(0, len(seeds), s.chunk):
        part = seeds[i : i + s.chunk]
        for ep in run_batch([world] * len(part), robot, net, s.seconds, part, record=False):
            for m in METRICS:
                rows[m].append(ep.metrics[m])
    return {m: _mean_ci(np.array(v)) for m, v in rows.items()}


def taught() -> dict[str, Network]:
    """The Fig 5 and Fig 6 networks (the paper's settings), and one tapping lesson's network."""
    robot = load_robot({"learning_rate_hz": 25.0})
    wh = Network("linear", INPUTS[:2], np.zeros((2, 2)), [0.0, 0.0], name="taught, Widrow-Hoff")
    pe = Network("threshold", INPUTS, np.zeros((2, 4)), [0.0, 0.0], name="taught, Perceptron")
    a = teach(
        room(),
        robot,
        wh,
        Demonstrator(robot),
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="random"),
        2000,
        seed=0,
    )
    b = teach(
        load_world(ROOM),
        robot,
        pe,
        Demonstrator(robot),
        TeachingSettings(rule="perceptron", eta=0.5, init="zero"),
        3000,
        seed=0,
    )
    tapper = load_robot({"learning_rate_hz": LESSON_HZ})
    c = teach(
        load_world(ROOM),
        tapper,
        taught_blank(),
        TappingDemonstrator(tapper),
        TeachingSettings(rule="widrow-hoff", eta=LESSON_ETA, init="random"),
        3000,
        seed=0,
        rounds=LESSON_ROUNDS,
    )
    tapped = "taught by tapping, Widrow-Hoff"
    a.network.name, b.network.name, c.network.name = wh.name, pe.name, tapped
    return {wh.name: a.network, pe.name: b.network, tapped: c.network}  # type: ignore[dict-item]


def failures(s: Settings) -> dict[str, dict[str, int]]:
    """Fig 3's classifier over fig3_worlds worlds of each layout family, paper-fig2 driving."""
    f3 = fig3.Settings(worlds=s.fig3_worlds, first_seed=s.fig3_first_seed)
    robot, net = load_robot(), load_controller(f3.controller)
    seeds = list(range(f3.first_seed, f3.first_seed + f3.worlds))
    counts: dict[str, dict[str, int]] = {}
    for family in fig3.FAMILIES:
        found = dict.fromkeys(FAILURES, 0)
        for i in range(0, len(seeds), s.chunk):
            part = seeds[i : i + s.chunk]
            if family == "random":
                worlds = [fig3.random_world(f3)] * len(part)
            else:
                worlds = [fig3.beside_world(f3, sd) for sd in part]
            for ep in run_batch(worlds, robot, net, f3.seconds, part):
                for kind in {f.kind for f in classify(ep, robot)}:
                    found[kind] += 1
        counts[family] = found
    return counts


def run(
    out_dir: Path, progress: Progress | None = None, settings: Settings = Settings()
) -> Section:
    """Score every controller on the same worlds, then count Fig 3's failures."""
    say, s = quiet(progress), settings
    robot = load_robot()
    seeds = list(range(s.first_seed, s.first_seed + s.worlds))
    nets = {
        name: load_controller(name)
        for name in preset_names()
        if set(load_controller(name).inputs) <= set(robot.names)
    }
    say("teaching the Fig 5 and Fig 6 networks")
    nets |= taught()
    scores = {}
    for name, net in nets.items():
        say(f"{name}: {s.worlds} worlds")
        scores[name] = _score(net, s, seeds)
    say(f"Fig 3's classifier over {s.fig3_worlds} worlds of each family")
    counts = failures(s)
    return Section(KEY, TITLE, PAPER, _body(s, scores, counts, seeds), [], _metrics(scores, counts))


def _body(s: Settings, scores: dict, counts: dict, seeds: list[int]) -> str:
    rows = [
        [name, *(f"{sc[m][0]:.3f} ± {sc[m][1]:.3f}" for m in METRICS)]
        for name, sc in sorted(scores.items(), key=lambda kv: -kv[1][METRICS[0]][0])
    ]
    f3rows = []
    for kind in FAILURES:
        cells = []
        for family in fig3.FAMILIES:
            k = counts[family][kind]
            lo, hi = wilson_interval(k, s.fig3_worlds)
            cells.append(f"{k / s.fig3_worlds:.1%} ({lo:.1%} – {hi:.1%})")
        f3rows.append([kind, *cells])
    return "\n".join(
        [
            f"Every preset that reads this robot's sensors, and the networks taught with the "
            f"paper's settings (Fig 5: Widrow-Hoff, obstacle sensors only; Fig 6: Perceptron) "
            "and one tapping lesson (seed 0, as in the study), "
            f"each drove the same {s.worlds:,} random worlds ({s.obstacles} obstacles, "
            f"{s.targets} targets, seeds {seeds[0]}–{seeds[-1]}, {s.seconds:.0f} s each). "
            "Means ± the half-widths of their Student-t 95 % intervals, best gatherer first:",
            "",
            table(["controller", *(m.replace("_", " ") for m in METRICS)], rows),
            "",
            f"Fig 3's failures, `paper-fig2` driving {s.fig3_worlds:,} worlds of each layout "
            "family (share of worlds with at least one; Wilson 95 % intervals):",
            "",
            table(["failure", *fig3.FAMILIES], f3rows),
        ]
    )


def _metrics(scores: dict, counts: dict) -> dict:
    return {
        "controllers": {
            name: {m: {"mean": v[0], "ci95": v[1]} for m, v in sc.items()}
            for name, sc in scores.items()
        },
        "fig3_counts": counts,
    }
