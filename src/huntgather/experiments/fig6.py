"""Fig 6: Perceptron training, the first corner, and retraining that one corner.

A demonstrator drives the furnished room (with its targets) for a single pass of 3000 samples
while two threshold units, fed by all four sensors and started from zero, learn with the
Perceptron rule at eta = 0.5. The trained robot then drives alone from the start. The "first
corner" is the first place the teacher turned away from an obstacle; the experiment measures
which way the trained robot turns there, retrains with one more pass through that corner
(the robot returned to the start and driven through the corner once more, starting from the
trained weights), and measures the turn, and everything else, again.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from huntgather.experiments.base import Progress, Section, quiet, table
from huntgather.experiments.fig5 import ROOM
from huntgather.experiments.taught import evaluate, learning_figure, panels, random_worlds
from huntgather.sim.episode import Episode
from huntgather.sim.network import Network
from huntgather.sim.presets import INPUTS
from huntgather.sim.robot import DT, load_robot
from huntgather.sim.runner import run_batch
from huntgather.sim.world import load_world
from huntgather.teach.lesson import TeachingSession, teach, with_start
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.teachers import Demonstrator

KEY = "fig6"
#: Rough seconds it takes here, so that the slowest experiments are started first.
COST = 20
TITLE = "Fig 6 — training with the Perceptron rule, and retraining the first corner"
PAPER = (
    "The network had weights initialised to zero with all sensor input units connected to both "
    "actuator units. The robot was manually controlled over a single pass of the path shown in "
    "Figure 6(a), applying the learning rule with a learning rate η of 0.5 over 3000 sensor - "
    "actuator pairs. When the vehicle was returned to the starting position to run "
    "autonomously, it initially had a problem at the first corner where it turned in an "
    "unexpected direction (Figure 6(b)). The behaviour that followed was reasonable in that "
    "performed obstacle avoidance, but not quite as it was trained. [...] The first corner is a "
    "situation that it saw only once at the very beginning of session. When the robot had some "
    "additional training by a single pass through that corner, the useful hunting behaviour "
    "shown in Figure 6(c) emerged."
)


@dataclass(frozen=True)
class Settings:
    """The paper's settings, the retraining pass and the evaluation."""

    samples: int = 3000
    eta: float = 0.5
    learn_hz: float = 25.0
    seed: int = 0
    #: The retraining pass starts this long before the first corner (None: from the start
    #: pose, as the paper's robot was returned to the start) and goes on `past_s` beyond it.
    lead_s: float | None = None
    past_s: float = 3.0
    try_seconds: float = 90.0
    #: The robot "reaches" the corner within this distance of where the teacher turned (m).
    corner_reach: float = 0.35
    worlds: int = 50
    world_seconds: float = 60.0
    first_world_seed: int = 6000
    obstacles: int = 6
    targets: int = 3


def first_corner(session: TeachingSession) -> int | None:
    """Index of the first sample where the teacher turned with an obstacle, and no target, seen."""
    obstacle = session.x[:, :2].max(axis=1) > 0
    target = session.x[:, 2:4].max(axis=1) > 0
    turning = np.isin(session.commands, ["left", "right"])
    hits = np.flatnonzero(turning & obstacle & ~target)
    return int(hits[0]) if hits.size else None


def turn_at(episode: Episode, where: np.ndarray, reach: float) -> tuple[str, float | None]:
    """Which way a run turned over the 2 s after it first came within reach of a place."""
    near = np.flatnonzero(np.hypot(*(episode.poses[:, :2] - where).T) <= reach)
    if near.size == 0:
        return "never reached", None
    k = int(near[0])
    later = min(k + round(2.0 / DT), len(episode.poses) - 1)
    change = float(episode.poses[later, 2] - episode.poses[k, 2])
    if abs(change) < np.radians(10):
        return "straight on", k * DT
    return ("left" if change > 0 else "right"), k * DT


def agreement(net: Network, session: TeachingSession, rows: slice = slice(None)) -> float:
    """Share of the demonstration's samples (or some of them) whose every unit it gets right."""
    x, z = session.x[rows], session.zeta[rows]
    return float(np.mean(np.all(net.outputs(x) == z, axis=1))) if len(x) else float("nan")


def run(
    out_dir: Path, progress: Progress | None = None, settings: Settings = Settings()
) -> Section:
    """Teach one pass, find the first corner, retrain it, and measure before and after."""
    say, s = quiet(progress), settings
    robot, teaching_robot = load_robot(), load_robot({"learning_rate_hz": s.learn_hz})
    world = load_world(ROOM)
    blank = Network("threshold", INPUTS, np.zeros((2, 4)), [0.0, 0.0], name="perceptron")
    say(f"teaching a single pass of {s.samples} samples")
    session = teach(
        world,
        teaching_robot,
        blank,
        Demonstrator(teaching_robot),
        TeachingSettings(rule="perceptron", eta=s.eta, init="zero"),
        s.samples,
        seed=s.seed,
    )
    corner = first_corner(session)
    if corner is None:
        raise RuntimeError("the demonstration never turned away from an obstacle")
    where, taught_turn = session.pose[corner, :2], session.commands[corner]
    start = 0 if s.lead_s is None else max(0, corner - round(s.lead_s * s.learn_hz))
    say("retraining one pass through the first corner")
    again = teach(
        with_start(world, tuple(session.pose[start])),
        teaching_robot,
        session.network,
        Demonstrator(teaching_robot),
        TeachingSettings(rule="perceptron", eta=s.eta, init="network"),
        corner - start + round(s.past_s * s.learn_hz),
        seed=s.seed,
        tag="retrain",
    )
    retrained = again.network
    retrained.name = "perceptron-retrained"
    say("running both from the start, and in random worlds")
    before, after = run_batch(
        [world, world], robot, [session.network, retrained], s.try_seconds, [s.seed, s.seed]
    )
    seeds = list(range(s.first_world_seed, s.first_world_seed + s.worlds))
    scores = evaluate(
        [session.network, retrained],
        random_worlds(s.obstacles, s.targets),
        robot,
        s.world_seconds,
        seeds,
    )
    turns = [turn_at(ep, where, s.corner_reach) for ep in (before, after)]
    panels(
        session,
        robot,
        [
            (before, f"(b) after training: at the first corner, {turns[0][0]}"),
            (after, f"(c) after retraining the corner: {turns[1][0]}"),
        ],
        out_dir / "fig6_runs.png",
    )
    learning_figure(session, {"first corner": corner}, out_dir / "fig6_learning.png")
    window = slice(max(start, corner - round(2.0 * s.learn_hz)), start + len(again))
    body, metrics = _report(
        s, session, again, corner, window, taught_turn, turns, (before, after), scores, seeds
    )
    return Section(KEY, TITLE, PAPER, body, ["fig6_runs.png", "fig6_learning.png"], metrics)


def _report(s, session, again, corner, window, taught_turn, turns, runs, scores, seeds):
    nets = [session.network, again.network]
    where = (
        "from the start pose"
        if s.lead_s is None
        else f"from {session.t[window.start]:.0f} s, {s.lead_s:.0f} s before it"
    )
    rows = []
    for label, net, (turn, when), ep, sc in zip(
        ["trained (one pass)", "retrained at the first corner"],
        nets,
        turns,
        runs,
        scores,
        strict=True,
    ):
        rows.append(
            [
                label,
                f"{turn}" + ("" if when is None else f" (at {when:.1f} s)"),
                ep.metrics["gathered"],
                ep.metrics["collisions"],
                f"{agreement(net, session, window):.1%}",
                f"{agreement(net, session):.1%}",
                f"{sc['gathered_per_minute']:.2f}",
                f"{sc['collisions_per_minute']:.2f}",
                f"{sc['coverage']:.1%}",
            ]
        )
    changed = np.abs(nets[1].weights - nets[0].weights).sum()
    body = "\n".join(
        [
            "A demonstrator drove the furnished room (`worlds/paper-arena.yaml`) for a single "
            f"pass of {len(session)} samples (one every {1 / s.learn_hz:.2f} s; "
            f"{len(session.path) * DT:.0f} s) while two threshold units fed by all four sensors, "
            f"from zero weights, learned with the Perceptron rule at η = {s.eta}. The first corner "
            f"is sample {corner} (at {session.t[corner]:.1f} s), where the teacher first turned "
            f"**{taught_turn}** away from an obstacle with no target in view. Retraining drove "
            f"through that corner once more ({len(again)} samples {where}, to {s.past_s:.0f} s "
            "past it), starting from the trained weights. Both networks then drove alone from the "
            "start "
            f"for {s.try_seconds:.0f} s, and in the same {s.worlds} random worlds "
            f"({s.obstacles} obstacles, {s.targets} targets, seeds {seeds[0]}–{seeds[-1]}).",
            "",
            table(
                [
                    "network",
                    "turn at the first corner (taught: " + taught_turn + ")",
                    "gathered (room)",
                    "collisions (room)",
                    "agrees at the first corner",
                    "agrees with the whole demonstration",
                    "gathered/min (random)",
                    "collisions/min (random)",
                    "coverage (random)",
                ],
                rows,
            ),
            "",
            f"Retraining changed the weights by {changed:.2f} in total (sum of |Δw|). "
            "'Agrees' is the share of the original pass's samples on which the network's "
            "outputs equal the teacher's targets, over the samples around the first corner (from "
            "2 s before it to the end of the retraining pass) and over the whole pass: the first "
            "says whether the corner was mended, the second whether what was learned elsewhere "
            "was kept.",
        ]
    )
    metrics = {
        "samples": len(session),
        "eta": s.eta,
        "learn_hz": s.learn_hz,
        "first_corner_sample": corner,
        "taught_turn": taught_turn,
        "turn_before": turns[0][0],
        "turn_after": turns[1][0],
        "agreement_before": agreement(nets[0], session),
        "agreement_after": agreement(nets[1], session),
        "corner_agreement_before": agreement(nets[0], session, window),
        "corner_agreement_after": agreement(nets[1], session, window),
        "random_before": scores[0],
        "random_after": scores[1],
        "weights_before": nets[0].weights.tolist(),
        "weights_after": nets[1].weights.tolist(),
        "retrain_samples": len(again),
    }
    return body, metrics
