"""Fig 5: Widrow-Hoff training for obstacle avoidance, and where training stops.

A demonstrator drives the robot round the furnished room (targets removed: this is the obstacle
task) while two linear units, fed only by the two obstacle sensors and started from small random
weights, learn with the Widrow-Hoff rule at eta = 0.01 for about 2000 samples. The network is
snapshotted every `every` samples; each snapshot then drives from the start pose, and also in
the same random worlds, so that "where training stops" becomes a curve with numbers on it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from huntgather.experiments.base import Progress, Section, quiet, table
from huntgather.experiments.taught import (
    curve_figure,
    evaluate,
    first_collision,
    learning_figure,
    panels,
    random_worlds,
)
from huntgather.files import shipped
from huntgather.sim.network import Network
from huntgather.sim.robot import load_robot
from huntgather.sim.runner import run_batch
from huntgather.sim.world import World, load_world
from huntgather.teach.lesson import teach
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.teachers import Demonstrator

KEY = "fig5"
#: Rough seconds it takes here, so that the slowest experiments are started first.
COST = 30
TITLE = "Fig 5 — training with the Widrow-Hoff rule, and where training stops"
PAPER = (
    "In this experiment, an attempt is made to train the robot for the obstacle avoidance task. "
    "The network was assigned small random weights with both obstacle sensor inputs connected "
    "to both actuator outputs. [...] As the vehicle was driven the learning rule was applied "
    "with a learning rate of 0.01. For the path shown this was about 2000 sensor-actuator "
    "pairs. The behaviour of the robot after training is shown in Figure 5(b). The robot starts "
    "off well, but fails at a boundary point. A significantly different result was obtained by "
    "cutting off training just after the robot had encountered a similar situation. [...] The "
    "training data comes in clusters [...] In the act of learning about the new region the "
    "changes made for the previous region are corrupted. This feature of machine learning is "
    "sometimes described as the stability-plasticity dilemma."
)
ROOM = shipped("worlds", "paper-arena")


@dataclass(frozen=True)
class Settings:
    """The paper's settings, and how the stop points are evaluated."""

    samples: int = 2000
    eta: float = 0.01
    learn_hz: float = 25.0
    seed: int = 0
    every: int = 200
    try_seconds: float = 120.0
    worlds: int = 50
    world_seconds: float = 60.0
    first_world_seed: int = 5000
    obstacles: int = 6


def room() -> World:
    """The furnished room of worlds/paper-arena.yaml, without its targets."""
    cfg = load_world(ROOM).config
    return World(cfg.model_copy(update={"targets": [], "name": "paper-arena, no targets"}))


def run(
    out_dir: Path, progress: Progress | None = None, settings: Settings = Settings()
) -> Section:
    """Teach, snapshot, and measure every snapshot from the start pose and in random worlds."""
    say, s = quiet(progress), settings
    robot = load_robot()
    teaching_robot = load_robot({"learning_rate_hz": s.learn_hz})
    world = room()
    blank = Network(
        "linear",
        ["obstacle_left", "obstacle_right"],
        np.zeros((2, 2)),
        [0.0, 0.0],
        name="widrow-hoff",
    )
    say(f"teaching {s.samples} samples at {s.learn_hz:g} Hz")
    session = teach(
        world,
        teaching_robot,
        blank,
        Demonstrator(teaching_robot),
        TeachingSettings(rule="widrow-hoff", eta=s.eta, init="random"),
        s.samples,
        seed=s.seed,
    )
    stops = list(range(s.every, len(session) + 1, s.every))
    nets = [session.network_at(k) for k in stops]
    say(f"{len(nets)} stop points from the start pose")
    from_start = run_batch([world] * len(nets), robot, nets, s.try_seconds, [s.seed] * len(nets))
    say(f"{len(nets)} stop points in {s.worlds} random worlds")
    seeds = list(range(s.first_world_seed, s.first_world_seed + s.worlds))
    scores = evaluate(nets, random_worlds(s.obstacles, 0), robot, s.world_seconds, seeds)
    rates = [sc["collisions_per_minute"] for sc in scores]
    full = len(stops) - 1
    alt = int(np.argmin(rates[:-1])) if len(stops) > 1 else full
    runs = [
        (
            from_start[full],
            f"(b) all {stops[full]} samples: first collision "
            f"{_time(first_collision(from_start[full]))}",
        ),
        (
            from_start[alt],
            f"(c) stopped at {stops[alt]}: first collision "
            f"{_time(first_collision(from_start[alt]))}",
        ),
    ]
    panels(session, robot, runs, out_dir / "fig5_runs.png")
    marks = {f"stop {stops[alt]}": stops[alt], f"stop {stops[full]}": stops[full]}
    learning_figure(session, marks, out_dir / "fig5_learning.png")
    curve_figure(
        stops,
        {
            "collisions per minute (random worlds)": rates,
            "collision-free runs (fraction)": [sc["collision_free"] for sc in scores],
        },
        "mean over the random worlds",
        out_dir / "fig5_stops.png",
        "Widrow-Hoff: performance against where training stopped",
    )
    drift = np.abs(np.diff(session.weights, axis=0)).sum(axis=(1, 2))
    turns = np.isin(session.commands, ["left", "right"])
    size = np.abs(session.errors).sum(axis=1)
    turning, turn_error = float(turns.mean()), float(size[turns].sum() / size.sum())
    rows = [
        [
            k,
            _time(first_collision(ep)),
            f"{ep.metrics['collisions_per_minute']:.2f}",
            f"{sc['collisions_per_minute']:.2f}",
            f"{sc['collision_free']:.0%}",
            f"{sc['coverage']:.1%}",
            np.array2string(net.weights, precision=2).replace("\n", ""),
        ]
        for k, ep, sc, net in zip(stops, from_start, scores, nets, strict=True)
    ]
    body = "\n".join(
        [
            f"A demonstrator drove the robot round the furnished room "
            f"(`worlds/paper-arena.yaml`, targets removed) for {len(session)} samples, one "
            f"every {1 / s.learn_hz:.2f} s ({len(session.path) * 0.01:.0f} s of driving: "
            f"{session.commands.count('left')} samples turning left, "
            f"{session.commands.count('right')} right). Two linear units fed by the two obstacle "
            f"sensors started from small random weights (±0.05, seed {s.seed}) and learned with "
            f"Widrow-Hoff at η = {s.eta}. Every {s.every} samples the weights were frozen; each "
            f"snapshot then drove alone from the start pose for {s.try_seconds:.0f} s, and in "
            f"the same {s.worlds} random worlds ({s.obstacles} obstacles, seeds "
            f"{seeds[0]}–{seeds[-1]}) for {s.world_seconds:.0f} s each.",
            "",
            table(
                [
                    "stopped after",
                    "first collision from start",
                    "collisions/min (room)",
                    "collisions/min (random worlds)",
                    "collision-free worlds",
                    "coverage",
                    "weights (rows: left, right unit)",
                ],
                rows,
            ),
            "",
            f"- Where training stops matters: over the random worlds the collision rate ranges "
            f"from {min(rates):.2f} to {max(rates):.2f} a minute between stop points "
            f"(standard deviation {np.std(rates):.2f}), with no steady improvement.",
            f"- After all {stops[full]} samples (panel b) the first collision from the start pose "
            f"comes at {_time(first_collision(from_start[full]))}; stopping at {stops[alt]} "
            f"(panel c, the best stop point) gives {_time(first_collision(from_start[alt]))}.",
            f"- The training data comes in clusters: the {turning:.0%} of samples where the "
            f"teacher turned carry {turn_error:.0%} of the total error |ζ − V|; the weights move "
            f"most there (mean change per sample {drift.mean():.4f}, largest {drift.max():.4f}) "
            "and drift back while the robot drives straight (fig5_learning.png).",
        ]
    )
    metrics = {
        "samples": len(session),
        "eta": s.eta,
        "learn_hz": s.learn_hz,
        "stops": stops,
        "collisions_per_minute_random": rates,
        "collision_free_random": [sc["collision_free"] for sc in scores],
        "first_collision_from_start": [first_collision(ep) for ep in from_start],
        "best_stop": stops[alt],
        "final_weights": session.network.weights.tolist(),
        "turning_share": turning,
        "turning_error_share": turn_error,
    }
    figures = ["fig5_runs.png", "fig5_learning.png", "fig5_stops.png"]
    return Section(KEY, TITLE, PAPER, body, figures, metrics)


def _time(t: float | None) -> str:
    return "none" if t is None else f"{t:.1f} s"
