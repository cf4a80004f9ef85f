"""Fig 6(c) again, by correcting: the taught robot drives and the teacher takes over where it errs.

Fig 6's robot was taught one pass of the furnished room with the Perceptron rule; the paper then
mended its first corner with "additional training by a single pass through that corner", and
"the useful hunting behaviour [...] emerged". Here the same taught network drives the room on its
own while the same demonstrator watches; wherever the network's command differs from the one
the demonstrator would give, the demonstrator takes over for a moment (`Settings.hold`) and the
network learns from what it is shown then, and only then (the paper's retraining of the first
corner and of CORGI's left turns; HG-DAgger, Kelly et al. 2019). The corrected robot then drives
the room alone, and the same random worlds as Fig 6's networks, beside the hand-wired threshold
controller paper-fig4b.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from huntgather.evaluate.probes import BALL_GAP, readings_at_a_ball, wheels_at_a_ball
from huntgather.experiments.base import Progress, Section, quiet, table
from huntgather.experiments.fig5 import ROOM
from huntgather.experiments.fig6 import Settings as Fig6Settings
from huntgather.experiments.taught import evaluate, random_worlds
from huntgather.live.session import LiveSession
from huntgather.sim.network import Network
from huntgather.sim.presets import INPUTS, load_controller
from huntgather.sim.robot import DT, Robot, load_robot
from huntgather.sim.runner import run_batch
from huntgather.sim.world import load_world
from huntgather.teach.commands import targets_for
from huntgather.teach.lesson import teach
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.teachers import Demonstrator

KEY = "correcting"
COST = 30
TITLE = "Fig 6(c) by correcting — the teacher takes over where the taught robot goes wrong"
PAPER = (
    "The first corner is a situation that it saw only once at the very beginning of session. "
    "When the robot had some additional training by a single pass through that corner, the "
    "useful hunting behaviour shown in Figure 6(c) emerged."
)


@dataclass(frozen=True)
class Settings:
    """Fig 6's lesson, then the correcting drive."""

    fig6: Fig6Settings = field(default_factory=Fig6Settings)
    #: Simulated seconds the taught robot drives the room while the teacher watches.
    correct_seconds: float = 120.0
    #: How long a take-over lasts once the teacher steps in (s).
    hold: float = 1.0


def correct(net: Network, s: Settings) -> tuple[Network, dict[str, float]]:
    """Let net drive the room in watch mode; take over where its command is not the teacher's.

    Returns the corrected network and what happened: samples learned, take-overs, and the
    share of the drive the teacher had the controls.
    """
    robot = load_robot({"learning_rate_hz": s.fig6.learn_hz})
    session = LiveSession(
        load_world(ROOM), robot, net, "perceptron", s.fig6.eta, seed=s.fig6.seed,
        init="network", mode="watch",
    )  # fmt: skip
    teacher = Demonstrator(robot)
    teacher.reset(session.lesson.rng)
    table_ = session.learning.table
    steps, hold, takeovers, held = round(s.correct_seconds / DT), 0, 0, 0
    for _ in range(steps):
        command = teacher.command(session.sim)  # what the teacher would do now
        if hold == 0 and not np.array_equal(session.network_outputs, targets_for(table_, command)):
            hold, takeovers = round(s.hold / DT), takeovers + 1
        if hold:
            session.step(command, takeover=True)
            hold, held = hold - 1, held + 1
        else:
            session.step(None)
    session.close()
    corrected = session.network
    corrected.name = "perceptron-corrected"
    return corrected, {
        "samples": session.samples,
        "takeovers": takeovers,
        "teacher_share": held / steps,
    }


def _why_not_still(net: Network, robot: Robot, wheels: np.ndarray) -> str:
    """One sentence on why the corrected robot does or does not stand still at a ball.

    Each unit's net input there, from its bias and its weights on what it reads.
    """
    if not np.any(wheels):
        return "The corrected robot stands still there."
    readings = readings_at_a_ball(robot)
    x = readings[[robot.names.index(name) for name in net.inputs]]
    act = net.weights @ x + net.bias
    on = [
        f"unit {i + 1}'s {act[i]:+.2f} (its bias {net.bias[i]:g} outweighs the "
        f"{act[i] - net.bias[i]:+.2f} its weights take away)"
        for i in range(len(act))
        if act[i] > 0
    ]
    return (
        f"Its target sensors read {x.max():.2f} there, and the net input "
        + ", ".join(on)
        + " stays above 0: that unit stays on, so the robot never rests at a ball."
    )


def run(
    out_dir: Path, progress: Progress | None = None, settings: Settings = Settings()
) -> Section:
    """Teach Fig 6's pass, correct it by taking over, and test it against paper-fig4b."""
    say, s, f = quiet(progress), settings, settings.fig6
    teaching_robot, robot = load_robot({"learning_rate_hz": f.learn_hz}), load_robot()
    world = load_world(ROOM)
    blank = Network("threshold", INPUTS, np.zeros((2, 4)), [0.0, 0.0], name="perceptron")
    say(f"correcting: teaching Fig 6's pass of {f.samples} samples")
    session = teach(
        world, teaching_robot, blank, Demonstrator(teaching_robot),
        TeachingSettings(rule="perceptron", eta=f.eta, init="zero"), f.samples, seed=f.seed,
    )  # fmt: skip
    say(f"correcting: {s.correct_seconds:g} s of the robot driving, the teacher taking over")
    corrected, how = correct(session.network, s)
    fig4b = load_controller("paper-fig4b")
    nets = [session.network, corrected, fig4b]
    runs = run_batch([world] * 3, robot, nets, f.try_seconds, [f.seed] * 3)
    seeds = list(range(f.first_world_seed, f.first_world_seed + f.worlds))
    scores = evaluate(nets, random_worlds(f.obstacles, f.targets), robot, f.world_seconds, seeds)
    labels = ["taught (one pass)", "corrected by taking over", "paper-fig4b (hand-wired)"]
    at_ball = [wheels_at_a_ball(net, robot) for net in nets]
    rows = [
        [
            label,
            ep.metrics["gathered"],
            ep.metrics["collisions"],
            f"{sc['gathered_per_minute']:.2f}",
            f"{sc['collisions_per_minute']:.2f}",
            f"{wheels[0]:+.0f} {wheels[1]:+.0f}",
        ]
        for label, ep, sc, wheels in zip(labels, runs, scores, at_ball, strict=True)
    ]
    as_good = (
        scores[1]["gathered_per_minute"] >= scores[2]["gathered_per_minute"]
        and runs[1].metrics["gathered"] > 0
    )
    body = "\n".join(
        [
            f"Fig 6's network (one pass of {len(session)} samples, Perceptron rule, η = {f.eta}) "
            f"drove the room for {s.correct_seconds:g} s while the demonstrator watched; it took "
            f"over {how['takeovers']} times for {s.hold:g} s each ({how['teacher_share']:.0%} of "
            f"the drive), and the network learned from those {how['samples']} samples only. "
            f"Each network then drove the room alone from the start for {f.try_seconds:g} s, and "
            f"the same {f.worlds} random worlds as Fig 6's (seeds {seeds[0]}–{seeds[-1]}).",
            "",
            table(
                [
                    "network",
                    "gathered (room)",
                    "collisions (room)",
                    "gathered/min (random)",
                    "collisions/min (random)",
                    "wheels at a ball ahead",
                ],
                rows,
            ),
            "",
            "The corrected robot "
            + ("gathers in the room and at least as well as" if as_good else "falls short of")
            + " paper-fig4b in the random worlds. A ball is gathered only when the robot rests "
            "beside it; 'wheels at a ball ahead' are the motor commands with one ball "
            f"{BALL_GAP:g} m past the front of the body and nothing else in sight, where both "
            "must be 0. " + _why_not_still(corrected, robot, at_ball[1]),
        ]
    )
    metrics = {
        "correcting": how,
        "room": {lab: ep.metrics for lab, ep in zip(labels, runs, strict=True)},
        "random": dict(zip(labels, scores, strict=True)),
        "as_good_as_fig4b": as_good,
        "wheels_at_a_ball": dict(zip(labels, (w.tolist() for w in at_ball), strict=True)),
        "weights_corrected": corrected.weights.tolist(),
        "bias_corrected": corrected.bias.tolist(),
    }
    return Section(KEY, TITLE, PAPER, body, [], metrics)
