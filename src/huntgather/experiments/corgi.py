"""§4 and Fig 7: the real robot CORGI, taught by joystick, measured claim by claim.

A scripted joystick teacher drives the simulated CORGI (`robots/corgi.yaml`: first-order motors,
presence-only vision at 9 Hz that is right 89 % (obstacles) and 82 % (balls) of the time, the
controller and the learning loop at 8 Hz) around the training office while the Fig 7 network
(four threshold units, forward and reverse for each motor, zero weights) learns with the
Perceptron rule. The session follows §4: about two minutes of avoiding obstacles and halting at
balls with a left-turn bias, some further training favouring right turns, then about two
minutes emphasising turning towards balls and halting; three `teach` calls chained with
init="network". The trained network then runs alone over seeded runs in the training office and
in five unseen offices, and each §4 statement gets a number.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from huntgather.config import MotorConfig
from huntgather.experiments.base import Progress, Section, fmt, quiet, table
from huntgather.experiments.corgi_measures import (
    approach_summary,
    cpm,
    symmetric_response,
    turn_shares,
)
from huntgather.files import shipped
from huntgather.plots.demonstration import draw_demonstration
from huntgather.plots.trajectory import draw_episode, save
from huntgather.sim.episode import Episode
from huntgather.sim.network import Network
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import Robot, load_robot
from huntgather.sim.runner import run_batch
from huntgather.sim.world import World, load_world
from huntgather.teach.lesson import TeachingSession, session_seconds, teach, with_start
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.teachers import Demonstrator

KEY = "corgi"
#: Rough seconds it takes here, so that the slowest experiments are started first.
COST = 45
TITLE = "§4, Fig 7 — the real robot: inertia, noisy vision, two units per motor, joystick training"
PAPER = (
    "The obstacle sensor had a reliability of 89%, while the tennis ball sensor had a "
    "reliability of 82%. [...] the real robot has no velocity control and the time constant "
    "imposed by the inertia of the robot comes into play. [...] The robot was driven about the "
    "training environment for about two minutes, using a joystick to avoid obstacles and halt at "
    "tennis balls. Observation of the behaviour after two minutes of training showed that the "
    "robot favoured left hand turns to avoid obstacles, induced by a bias in the training "
    "operation. Some further training favouring right hand turns corrected this tendency. The "
    "robot would tend to run past tennis balls rather than stopping, so a further two minutes "
    "of training was used to emphasise turning towards tennis balls and stopping. [...] In "
    "subsequent trials, it has never failed while in the training environment. It performs "
    "well in unseen environments: the performance level degrading as the performance of the "
    "sensory network degrades. [...] The noise from the tennis ball perception network made the "
    "approach to the tennis ball irregular [...] The network was able to learn the hunt and "
    "gather behaviour after only four minutes of training, which corresponds to about 2000 "
    "iterations through the learning cycle."
)
ROBOT_FILE = shipped("robots", "corgi")
TRAINING = shipped("worlds", "office-training")
UNSEEN = tuple(shipped("worlds", f"office-{i}") for i in range(1, 6))


@dataclass(frozen=True)
class Settings:
    """The teaching session (three phases at 8 Hz) and the evaluation budget."""

    avoid_samples: int = 900  # ~112 s at 8 Hz: "about two minutes"
    correct_samples: int = 200  # ~25 s: "some further training favouring right hand turns"
    ball_samples: int = 900  # ~112 s: "a further two minutes"
    eta: float = 0.5
    bias: float = 0.3  # the teacher counts its favoured side 30 % clearer
    seed: int = 0
    seconds: float = 60.0
    training_runs: int = 12
    runs_per_unseen: int = 4
    reliabilities: tuple[float, ...] = (1.0, 0.9, 0.8, 0.7)
    first_run_seed: int = 7000


def joystick(robot: Robot, prefer: str | None, balls: bool = False) -> Demonstrator:
    """The scripted joystick: turns away from what the obstacle outputs can see (0.6 m).

    It halts 0.2 m short of a ball (the robot coasts).
    """
    return Demonstrator(
        robot,
        near=0.6,
        release=0.7,
        stop_gap=0.2,
        prefer=prefer,
        bias=0.3,
        steer_by_beams=balls,
    )


def variant(
    robot: Robot, obstacle: float | None = None, ball: float | None = None, motor: str | None = None
) -> Robot:
    """The robot with other sensor reliabilities or another motor model (model_copy)."""
    sensors = []
    for s in robot.config.sensors:
        r = obstacle if s.kind == "obstacle" else ball
        sensors.append(s if r is None else s.model_copy(update={"reliability": r}))
    update: dict = {"sensors": sensors}
    if motor is not None:
        update["motor"] = MotorConfig(model=motor, tau=robot.config.motor.tau)
    return Robot(robot.config.model_copy(update=update))


def without_reverse(net: Network) -> Network:
    """The same network with its reverse units (1 and 3) silenced: weights and bias zero."""
    out = net.copy()
    out.weights[[1, 3]] = 0.0
    out.bias[[1, 3]] = 0.0
    out.name = f"{net.name}-no-reverse"
    return out


def teach_corgi(robot: Robot, world: World, s: Settings, say: Progress):
    """The three chained phases; returns the sessions in order."""
    net = load_controller("corgi-fig7")
    phases = [
        ("avoid", "left", False, s.avoid_samples),
        ("correct", "right", False, s.correct_samples),
        ("balls", None, True, s.ball_samples),
    ]
    sessions: list[TeachingSession] = []
    here = world
    for i, (tag, prefer, balls, n) in enumerate(phases):
        say(f"teaching phase {tag}: {n} samples")
        sess = teach(
            here,
            robot,
            net,
            joystick(robot, prefer, balls),
            TeachingSettings(rule="perceptron", eta=s.eta, init="zero" if i == 0 else "network"),
            n,
            seed=s.seed + i,
            tag=tag,
        )
        sess.network.name = f"corgi-taught-{tag}"
        sessions.append(sess)
        net = sess.network
        here = with_start(world, tuple(sess.path[-1]))
    return sessions


def run(
    out_dir: Path, progress: Progress | None = None, settings: Settings = Settings()
) -> Section:
    """Teach CORGI in three phases, then measure every §4 statement over seeded runs."""
    say, s = quiet(progress), settings
    robot = load_robot(ROBOT_FILE)
    train_world = load_world(TRAINING)
    unseen = [load_world(p) for p in UNSEEN]
    sessions = teach_corgi(robot, train_world, s, say)
    nets = {
        "after avoidance (left-biased)": sessions[0].network,
        "after the right-turn correction": sessions[1].network,
        "final": sessions[2].network,
        "final, reverse units silenced": without_reverse(sessions[2].network),
    }
    # The runs: the training office, then each unseen office, with their own seeds.
    worlds = [train_world] * s.training_runs + [w for w in unseen for _ in range(s.runs_per_unseen)]
    seeds = list(range(s.first_run_seed, s.first_run_seed + len(worlds)))
    n_train = s.training_runs

    def split(eps: Sequence[Episode]) -> tuple[Sequence[Episode], Sequence[Episode]]:
        return eps[:n_train], eps[n_train:]

    say(f"running {len(nets)} networks x {len(worlds)} runs of {s.seconds:.0f} s")
    batch = run_batch(
        worlds * len(nets),
        robot,
        [n for n in nets.values() for _ in worlds],
        s.seconds,
        seeds * len(nets),
    )
    by_net = {k: batch[i * len(worlds) : (i + 1) * len(worlds)] for i, k in enumerate(nets)}
    final = nets["final"]
    sweep = {}
    for r in s.reliabilities:
        say(f"obstacle sensor reliability {r}")
        sweep[r] = split(
            run_batch(worlds, variant(robot, obstacle=r), final, s.seconds, seeds, record=False)
        )
    say("ideal motors, and a noise-free ball sensor")
    ideal = split(run_batch(worlds, variant(robot, motor="ideal"), final, s.seconds, seeds))
    clean_balls = run_batch(worlds, variant(robot, ball=1.0), final, s.seconds, seeds)

    base = split(by_net["final"])
    noreverse = split(by_net["final, reverse units silenced"])
    m: dict = {
        "samples": [len(x) for x in sessions],
        "teaching_seconds": [session_seconds(x) for x in sessions],
        "collisions_training": cpm(base[0]),
        "collisions_unseen": cpm(base[1]),
        "reliability_sweep": {
            str(r): {"training": cpm(a), "unseen": cpm(b)} for r, (a, b) in sweep.items()
        },
        "balls": approach_summary(by_net["final"], robot),
        "balls_noise_free": approach_summary(clean_balls, robot),
        "no_reverse_training": cpm(noreverse[0]),
        "no_reverse_unseen": cpm(noreverse[1]),
        "ideal_training": cpm(ideal[0]),
        "ideal_unseen": cpm(ideal[1]),
        "turns": {k: turn_shares(by_net[k], robot) for k in list(nets)[:3]},
        "symmetric": {k: symmetric_response(n) for k, n in nets.items()},
        "weights": {k: n.weights.tolist() for k, n in nets.items()},
        "bias": {k: n.bias.tolist() for k, n in nets.items()},
    }
    say("drawing")
    _teaching_figure(sessions, robot, out_dir / "corgi_teaching.png")
    _runs_figure(by_net["final"], n_train, s.runs_per_unseen, robot, out_dir / "corgi_runs.png")
    body = _body(s, sessions, m, robot)
    return Section(KEY, TITLE, PAPER, body, ["corgi_teaching.png", "corgi_runs.png"], m)


def _c(x: dict) -> str:
    return f"{x['mean']:.2f} ± {fmt(x['se'])} ({x['free']:.0%} of runs collision-free)"


def _body(s: Settings, sessions: list[TeachingSession], m: dict, robot: Robot) -> str:
    total = sum(m["samples"])
    secs = sum(m["teaching_seconds"])
    b, bc = m["balls"], m["balls_noise_free"]
    t = m["turns"]
    keys = list(t)
    rows = [
        [
            "obstacle avoidance in the training office (collisions/min)",
            _c(m["collisions_training"]),
            '"In subsequent trials, it has never failed while in the training environment."',
        ],
        [
            "... in the five unseen offices (collisions/min)",
            _c(m["collisions_unseen"]),
            '"It performs well in unseen environments"',
        ],
    ]
    for r, v in m["reliability_sweep"].items():
        rows.append(
            [
                f"obstacle sensor reliability {float(r):.2f}: training / unseen (coll./min)",
                f"{v['training']['mean']:.2f} / {v['unseen']['mean']:.2f} ± "
                f"{fmt(v['unseen']['se'])}",
                '"the performance level degrading as the performance of the sensory '
                'network degrades"',
            ]
        )
    rows += [
        [
            "approach to balls, last 0.5 m: median SD of heading error / of speed (82 % sensor)",
            f"{b['heading_sd_deg']:.1f}° / {b['speed_sd']:.3f} m/s (mean speed "
            f"{b['speed_mean']:.3f} m/s; {b['approaches']} approaches)",
            '"The noise from the tennis ball perception network made the approach to the tennis '
            'ball irregular"',
        ],
        [
            "... the same with a noise-free ball sensor",
            f"{bc['heading_sd_deg']:.1f}° / {bc['speed_sd']:.3f} m/s ({bc['approaches']} "
            "approaches)",
            "(control)",
        ],
        [
            "approaches that halted at the ball (gathered) / came within 0.15 m",
            f"{b['halted']:.0%} / {b['reached']:.0%} (noise-free: {bc['halted']:.0%} / "
            f"{bc['reached']:.0%})",
            '"The robot would tend to run past tennis balls rather than stopping"',
        ],
        [
            "reverse units on / silenced: unseen offices (collisions/min)",
            f"{m['collisions_unseen']['mean']:.2f} / {m['no_reverse_unseen']['mean']:.2f} ± "
            f"{fmt(m['no_reverse_unseen']['se'])} (training office: "
            f"{m['collisions_training']['mean']:.2f} / {m['no_reverse_training']['mean']:.2f})",
            '"the motors had to be reversed to achieve a fast enough response"',
        ],
        [
            "left share of turns with an obstacle reported: after avoidance / after correction "
            "/ final",
            " / ".join(
                "no turns" if np.isnan(t[k]["left_share"]) else f"{t[k]['left_share']:.0%}"
                for k in keys
            )
            + " (obstacle on both outputs: "
            + " / ".join(m["symmetric"][k] for k in keys)
            + ")",
            '"the robot favoured left hand turns [...] Some further training favouring right '
            'hand turns corrected this tendency"',
        ],
        [
            "inertia on (first order, τ = 0.4 s) / off (ideal): unseen offices (coll./min)",
            f"{m['collisions_unseen']['mean']:.2f} / {m['ideal_unseen']['mean']:.2f} ± "
            f"{fmt(m['ideal_unseen']['se'])} (training office: "
            f"{m['collisions_training']['mean']:.2f} / {m['ideal_training']['mean']:.2f})",
            '"The trained controller was able to compensate the inertial effects of the robot"',
        ],
        [
            "learning iterations (simulated teaching time)",
            f"{total} ({secs / 60:.1f} min at {robot.config.learning_rate_hz:g} Hz)",
            '"after only four minutes of training, which corresponds to about 2000 iterations"',
        ],
    ]
    runs = f"{m['collisions_training']['runs']} + {m['collisions_unseen']['runs']}"
    return "\n".join(
        [
            "A scripted joystick (the demonstrator, with the robot's own spin turns: the inner "
            "wheel reverses) taught the simulated CORGI (`robots/corgi.yaml`) in the training "
            "office (`worlds/office-training.yaml`) in three chained sessions of the Fig 7 "
            f"network (preset `corgi-fig7`, Perceptron rule, η = {s.eta}, zero weights): "
            f"{m['samples'][0]} samples avoiding obstacles with a left preference "
            f"(ties counted {s.bias:.0%} clearer on the left), {m['samples'][1]} favouring "
            f"right turns, {m['samples'][2]} steering to balls by the robot's own ball outputs "
            "and halting 0.2 m short (the robot coasts). Each trained network then drove alone "
            f"for {s.seconds:.0f} s in {runs} seeded runs (training office; "
            f"{s.runs_per_unseen} in each of `worlds/office-1` … `office-5`); the noise and "
            "the runs are seeded, so every number here is reproducible. ± is one standard "
            "error over runs.",
            "",
            table(["§4 statement, measured", "value", "the paper"], rows, align="lrl"),
            "",
            "Heading error is the angle between the heading and the bearing to the ball; its "
            "spread and the spread of the speed are taken over each approach's last 0.5 m "
            "(front of the body to the ball's edge), and the median over approaches is shown. "
            "An approach 'halted' if it ended with the ball gathered (at rest for 0.5 s within "
            "0.15 m). 'Silenced' reverse units keep the trained forward units and zero the "
            "reverse units' weights and bias, so a spin becomes a pivot and backing up becomes "
            "a halt. The reliability sweep sets both obstacle outputs (the ball outputs stay at "
            "0.82). Left share counts controller steps that turn (one wheel faster than the "
            "other) while an obstacle output reads 1.",
        ]
    )


def _teaching_figure(sessions: list[TeachingSession], robot: Robot, path: Path) -> None:
    fig = Figure(figsize=(14, 4.6), layout="constrained")
    axes = fig.subplots(1, len(sessions))
    titles = [
        "(a) avoiding obstacles, left bias",
        "(b) favouring right turns",
        "(c) turning to balls and halting",
    ]
    for ax, sess, title in zip(axes, sessions, titles, strict=True):
        draw_demonstration(ax, sess, robot, colour_by="command")
        ax.set_title(f"{title}: {len(sess)} samples", fontsize=10)
    save(fig, path)


def _runs_figure(eps: Sequence[Episode], n_train: int, per: int, robot: Robot, path: Path) -> None:
    picks = [eps[0]] + [
        eps[n_train + i * per] for i in range(len(UNSEEN)) if n_train + i * per < len(eps)
    ]
    fig = Figure(figsize=(4.4 * len(picks), 4.6), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(picks)))
    for ax, ep in zip(axes, picks, strict=True):
        draw_episode(ax, ep, robot)
        ax.set_title(
            f"{ep.world.config.name}: {ep.metrics['collisions']} collisions, "
            f"{ep.metrics['gathered']} gathered",
            fontsize=10,
        )
    save(fig, path)
