"""A scripted lesson: a programmed teacher drives, the network learns, then drives alone.

This is ``huntgather teach`` without the command line: it fills in the lesson's defaults (the
paper's for each rule, and the tapping demonstrator's own lesson), builds the network to
train, checks that it fits the robot and that a route lies in the arena, teaches, lets the
trained network drive itself from the same start, and writes DIR/controller.yaml,
DIR/teaching.png and DIR/session.json (whose layout `session_summary` defines).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from huntgather.sim.episode import Episode
    from huntgather.sim.network import Network
    from huntgather.sim.robot import Robot
    from huntgather.sim.world import World
    from huntgather.teach.lesson import TeachingSession

#: The programmed teachers, by name.
TEACHERS = ("demonstrator", "tapping", "route")
#: The default route runs this far inside the walls (m).
ROUTE_INSET = 0.6


def blank_network(units: str) -> Network:
    """A network of two units of the given kind on the four default inputs, all weights zero."""
    from huntgather.config.controller_file import DEFAULT_INPUTS
    from huntgather.sim.network import Network

    return Network(units, list(DEFAULT_INPUTS), [[0.0] * 4] * 2, [0.0, 0.0])


def default_route(world: World) -> list[tuple[float, float]]:
    """A loop ROUTE_INSET inside the walls, from the corner nearest the start, anticlockwise."""
    w, h, d = world.width, world.height, ROUTE_INSET
    if w <= 2 * d or h <= 2 * d:
        raise ValueError(
            f"the arena ({w:g} m x {h:g} m) is too small for the default route "
            f"{d:g} m inside the walls; give one with --route"
        )
    corners = [(d, d), (w - d, d), (w - d, h - d), (d, h - d)]
    sx, sy, _ = world.config.start.pose
    first = min(range(4), key=lambda k: math.hypot(corners[k][0] - sx, corners[k][1] - sy))
    return corners[first:] + corners[:first]


@dataclass(frozen=True)
class ScriptedLesson:
    """What a scripted lesson did and wrote."""

    session: TeachingSession
    episode: Episode  # the trained network driving itself
    robot: Robot
    title: str
    summary: dict[str, Any]  # the contents of session.json
    files: dict[str, Path]  # controller, figure, summary, recording

    @property
    def taught(self) -> dict[str, Any]:
        """The lesson's own numbers: samples, seconds, targets gathered, collisions."""
        return self.summary["taught"]


def _teacher(name: str, robot: Robot, world: World, route: list[tuple[float, float]] | None):
    """The teacher by name; a route (default: `default_route`) must lie in the arena."""
    from huntgather.teach.tapping import TappingDemonstrator
    from huntgather.teach.teachers import Demonstrator, RouteFollower

    if name == "route":
        points = route or default_route(world)
        for x, y in points:
            if not (0 <= x <= world.width and 0 <= y <= world.height):
                raise ValueError(
                    f"--route: waypoint ({x:g}, {y:g}) lies outside the arena "
                    f"({world.width:g} m x {world.height:g} m)"
                )
        # Driven over and over, so that the samples, not the route, end the session.
        return RouteFollower(points, loops=1_000_000)
    if name == "tapping":
        return TappingDemonstrator(robot)
    return Demonstrator(robot)


def scripted_lesson(
    world: str | os.PathLike[str],
    record: Path,
    out: Path,
    robot: str | os.PathLike[str] | None = None,
    teacher: str = "demonstrator",
    rule: str = "widrow-hoff",
    eta: float | None = None,
    samples: int = 2000,
    init: str | None = None,
    controller: str | None = None,
    learn_hz: float | None = None,
    seed: int = 0,
    rounds: float | None = None,
    route: list[tuple[float, float]] | None = None,
    try_seconds: float = 60.0,
    progress: Callable[[int], None] | None = None,
    learning: Mapping[str, Any] | None = None,
) -> ScriptedLesson:
    """Teach a network with a programmed teacher and write what it learned.

    Args:
        world: the world file.
        record: the recording to write (must not exist).
        out: the directory for the rest.
        robot: the robot file (default: the paper's).
        teacher: one of TEACHERS. "tapping" brings its own lesson unless told otherwise:
            rounds, a learning rate in Hz and, for widrow-hoff, eta (`huntgather.teach.tapping`).
        rule: the learning rule.
        eta: the learning rate (default: RULE_DEFAULTS).
        samples: learning updates to make.
        init: zero, random or network (default: RULE_DEFAULTS; network with a controller).
        controller: a preset or controller file to start from; default: a blank network.
        learn_hz: learning samples per second; default: the robot's (every step).
        seed: the world's random objects, the initial weights and the teacher.
        rounds: seconds between moving the robot and scattering the targets.
        route: waypoints for the route teacher (default: `default_route`).
        try_seconds: how long the trained network then drives itself, from the same start.
        progress: called with the samples taught so far after each one (`lesson.teach`).
        learning: more of the lesson's `TeachingSettings` (delay, obstacle_weight, keep_rests,
            average, pocket, learning_rate, power_t); default: none, as `TeachingSettings` has
            them.

    Raises:
        ValueError: a network that does not fit the robot, or a route outside the arena.
    """
    import json

    from huntgather.config import dump_controller_config
    from huntgather.plots.demonstration import plot_teaching
    from huntgather.plots.trajectory import save
    from huntgather.sim.presets import load_controller
    from huntgather.sim.robot import BLANK, Robot, load_robot
    from huntgather.sim.runner import run
    from huntgather.sim.world import World, load_world
    from huntgather.teach.lesson import teach
    from huntgather.teach.rules import RULE_DEFAULTS, RULES
    from huntgather.teach.settings import TeachingSettings
    from huntgather.teach.tapping import LESSON_ETA, LESSON_HZ, LESSON_ROUNDS, taught_blank

    default_init, default_eta = RULE_DEFAULTS[rule]["init"], RULE_DEFAULTS[rule]["eta"]
    if teacher == "tapping":
        # The lesson the tapping demonstrator is measured with, unless told otherwise.
        default_eta = LESSON_ETA if rule == "widrow-hoff" else default_eta
        rounds = LESSON_ROUNDS if rounds is None else rounds
    eta = default_eta if eta is None else eta
    w, r = load_world(world), load_robot(robot)
    if learn_hz is None and teacher == "tapping" and r.config.learning_rate_hz is None:
        learn_hz = LESSON_HZ
    if learn_hz is not None:
        r = Robot(r.config.model_copy(update={"learning_rate_hz": learn_hz}), r.source)
    if controller is not None:
        net = load_controller(controller)
        init = init or "network"
    else:
        if init == "network":
            raise ValueError("--init network needs a starting network: give --controller")
        units = RULES[rule][0]
        net = taught_blank(units) if teacher == "tapping" else blank_network(units)
        init = init or default_init
    r.check_inputs(net.inputs, BLANK if controller is None else str(controller))
    net.name = f"taught-{rule}"
    net.description = f"taught by {teacher}, {rule}, eta {eta:g}, seed {seed}"
    guide = _teacher(teacher, r, w, route)

    out.mkdir(parents=True, exist_ok=True)
    record.parent.mkdir(parents=True, exist_ok=True)
    learned_with = TeachingSettings(rule=rule, eta=eta, init=init, **(learning or {}))
    session = teach(
        w, r, net, guide, learned_with, samples, seed=seed, record=record, rounds=rounds,
        progress=progress,
    )  # fmt: skip
    # The trained network drives itself in the same world (same random objects) from the start.
    alone = World(
        session.world.config.model_copy(update={"on_gather": w.config.on_gather}), w.source
    )
    episode = run(alone, r, session.network, try_seconds, seed)

    files = {"controller": out / "controller.yaml"}
    dump_controller_config(session.network.to_config(), files["controller"])
    name = w.config.name or Path(world).stem
    title = f"{rule} taught by {teacher} in {name}, seed {seed}"
    files["figure"] = save(plot_teaching(session, r, episode, title=title), out / "teaching.png")
    files["recording"] = record
    settings = {
        "world": str(world),
        "robot": None if robot is None else str(robot),
        "teacher": teacher,
        "route": None if teacher != "route" else [list(p) for p in guide.waypoints],
        "rounds": rounds,
        "rule": rule,
        "eta": eta,
        "init": init,
        "seed": seed,
        "learning_rate_hz": r.config.learning_rate_hz,
        "samples_requested": samples,
        "delay": learned_with.delay,
        # the rest of how it learned, as the recording's header keeps it
        "learning": learned_with.learning,
    }
    summary = session_summary(settings, session, episode, try_seconds, files)
    files["summary"] = out / "session.json"
    files["summary"].write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n")
    return ScriptedLesson(session, episode, r, title, summary, files)


def session_summary(
    settings: dict[str, Any],
    session: TeachingSession,
    episode: Episode,
    try_seconds: float,
    files: dict[str, Path],
) -> dict[str, Any]:
    """The layout of session.json.

    The lesson's settings, what the lesson did ("taught"), how the trained network then drove
    ("trained"), its weights and the files written.
    """
    from huntgather.teach.lesson import session_seconds

    taught = {
        "samples": len(session),
        "seconds": round(session_seconds(session), 6),
        "gathered": sum(e.kind == "gather" for e in session.events),
        "collisions": sum(e.kind == "collision" for e in session.events),
    }
    return {
        **settings,
        "taught": taught,
        "trained": {"seconds": try_seconds, "metrics": episode.metrics},
        "weights": session.network.weights.tolist(),
        "bias": session.network.bias.tolist(),
        "files": {key: str(files[key]) for key in ("controller", "figure", "recording")},
    }


__all__ = [
    "ROUTE_INSET",
    "TEACHERS",
    "ScriptedLesson",
    "blank_network",
    "default_route",
    "scripted_lesson",
    "session_summary",
]
