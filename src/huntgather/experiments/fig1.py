"""Fig 1: the four basic wirings of two sensors to two motors, and what each robot does.

Each Braitenberg preset (fear, aggression, love, explorer) drives a two-sensor robot (the
target pair only) in an open world without walls, with one stimulus ahead and to the left.
Measured per wiring: which way it first turns, how close it gets, its speed at the start, at
its closest approach and at the end, where the stimulus ends up relative to its heading, and
whether it came to rest. Each row is checked against the paper's bullet point for that wiring.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from huntgather.experiments.base import Progress, Section, fmt, jsonable, quiet, table, wrap_angle
from huntgather.plots.trajectory import plot_episodes, save
from huntgather.plots.wiring import plot_network
from huntgather.sim.episode import Episode
from huntgather.sim.network import Network
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import Robot, load_robot
from huntgather.sim.runner import run_batch
from huntgather.sim.simulator import REST_SPEED
from huntgather.sim.world import World, load_world

KEY = "fig1"
TITLE = "Fig 1 — the four basic connection strategies"
PAPER = (
    "In summary, • the uncrossed excitory connections cause the robot to avoid the sensed "
    "object, • the crossed excitory connections cause the robot to accelerate towards the sensed "
    "object, • the uncrossed inhibitory connections cause the robot to turn towards the sensed "
    "object and slow to a stop near it, and • the crossed excitory [sic: inhibitory] connections "
    "will cause the robot to slow in the presence of the sensed object and then accelerate away "
    "from it."
)
#: The paper's bullet point for each wiring, and the wiring itself.
CLAIMS = {
    "fear": ("uncrossed excitatory", "avoids the sensed object"),
    "aggression": ("crossed excitatory", "accelerates towards the sensed object"),
    "love": ("uncrossed inhibitory", "turns towards it and slows to a stop near it"),
    "explorer": ("crossed inhibitory", "slows in its presence, then accelerates away"),
}


@dataclass(frozen=True)
class Settings:
    """One open world, one stimulus, four wirings run side by side (no noise: seed is moot)."""

    wirings: tuple[str, ...] = ("fear", "aggression", "love", "explorer")
    seconds: float = 12.0
    seed: int = 0
    arena: tuple[float, float] = (5.0, 3.5)
    start: tuple[float, float, float] = (0.6, 1.6, 0.0)  # x, y, heading (degrees)
    #: Ahead and to the left (31° off the heading): in the left sensor's beam only, 0.72 m away.
    stimulus: tuple[float, float, float] = (1.45, 2.0, 0.06)  # x, y, radius
    #: Seconds over which the first turn is judged.
    turn_window: float = 2.0


def _world(s: Settings) -> World:
    """An open world (no walls) holding only the stimulus; the run ends once it is gathered."""
    x, y, r = s.stimulus
    return load_world(
        {
            "name": "fig1-open",
            "arena": {"width": s.arena[0], "height": s.arena[1]},
            "walls": False,
            "targets": [{"x": x, "y": y, "radius": r}],
            "start": {"x": s.start[0], "y": s.start[1], "heading_deg": s.start[2]},
        }
    )


def two_sensor_robot() -> Robot:
    """The default robot with only its target sensor pair, the stimulus sensors of Fig 1."""
    sensors = [c.model_dump() for c in load_robot().config.sensors if c.kind == "target"]
    return load_robot({"sensors": sensors})


def free_speed(network: Network, robot: Robot) -> float:
    """Forward speed with nothing in view: the speed the bias alone gives."""
    out = network.outputs(np.zeros(len(network.inputs)))
    return float(robot.wheel_targets(network.motor_values(out)).mean())


def measure(episode: Episode, network: Network, robot: Robot, s: Settings) -> dict[str, Any]:
    """The behaviour of one wiring: turn, approach, speeds, final bearing, rest."""
    tx, ty, tr = s.stimulus
    poses = episode.poses
    fx, fy = robot.front(poses)
    gap = np.hypot(tx - fx, ty - fy) - tr
    wheels = robot.wheel_targets(episode.motors)
    speed = wheels.mean(axis=1)
    closest = int(np.argmin(gap))
    bearing = [wrap_angle(math.atan2(ty - p[1], tx - p[0]) - p[2]) for p in (poses[0], poses[-1])]
    k = min(len(poses) - 1, round(s.turn_window / (episode.times[1] - episode.times[0])))
    turn = float(poses[k, 2] - poses[0, 2])
    if abs(turn) < math.radians(1.0):
        turned = "none"
    else:
        turned = "towards" if math.copysign(1.0, turn) == math.copysign(1.0, bearing[0]) else "away"
    at_rest = bool(np.max(np.abs(wheels[-1])) < REST_SPEED) or bool(episode.events_of("gather"))
    return {
        "initial_gap": float(gap[0]),
        "closest_approach": float(max(0.0, gap.min())),
        "closest_time": float(episode.times[closest]),
        "first_turn_deg": math.degrees(turn),
        "turned": turned,
        "free_speed": free_speed(network, robot),
        "start_speed": float(speed[0]),
        "speed_at_closest": float(speed[min(closest, len(speed) - 1)]),
        "min_speed": float(speed.min()),
        "peak_speed": float(speed.max()),
        "final_speed": float(speed[-1]),
        "final_bearing_deg": math.degrees(bearing[1]),
        "came_to_rest": at_rest,
        "seconds": float(episode.metrics["seconds"]),
    }


def agrees(name: str, m: dict[str, Any]) -> bool:
    """Whether a measured behaviour is what the paper's bullet point says for that wiring."""
    out_of_view = abs(m["final_bearing_deg"]) > 60.0
    if name == "fear":
        return m["turned"] == "away" and out_of_view and not m["came_to_rest"]
    if name == "aggression":
        return (
            m["turned"] == "towards"
            and m["closest_approach"] < 0.05
            and m["speed_at_closest"] > 1.5 * m["start_speed"]
        )
    if name == "love":
        return (
            m["turned"] == "towards"
            and m["came_to_rest"]
            and m["closest_approach"] < 0.15
            and abs(m["final_bearing_deg"]) < 30.0
        )
    if name == "explorer":
        return (
            m["turned"] == "away"
            and m["min_speed"] < 0.95 * m["free_speed"]
            and m["final_speed"] > 1.1 * m["min_speed"]
            and out_of_view
        )
    return False


def run(
    out_dir: Path, progress: Progress | None = None, settings: Settings = Settings()
) -> Section:
    """Run the four wirings in one batch, draw them and their wiring, and tabulate."""
    say = quiet(progress)
    s = settings
    robot = two_sensor_robot()
    world = _world(s)
    nets = [load_controller(name) for name in s.wirings]
    say(f"running {len(nets)} wirings for {s.seconds:.0f} s")
    episodes = run_batch([world] * len(nets), robot, nets, s.seconds, [s.seed] * len(nets))

    say("drawing runs and wiring diagrams")
    letters = "abcdefgh"
    panels = [
        (ep, f"({letters[i]}) {name}: {CLAIMS.get(name, ('', ''))[0]}")
        for i, (ep, name) in enumerate(zip(episodes, s.wirings, strict=True))
    ]
    save(plot_episodes(panels, robot, ncols=2), out_dir / "fig1_runs.png")
    fig = Figure(figsize=(10.4, 5.0), layout="constrained")
    for i, net in enumerate(nets):
        plot_network(net, fig.add_subplot(2, 2, i + 1))
    save(fig, out_dir / "fig1_networks.png")

    rows, metrics = [], {"settings": jsonable(vars(s)), "wirings": {}}
    for name, net, ep in zip(s.wirings, nets, episodes, strict=True):
        m = measure(ep, net, robot, s)
        m["agrees_with_paper"] = agrees(name, m)
        metrics["wirings"][name] = m
        wiring, claim = CLAIMS.get(name, ("?", "?"))
        rows.append(
            [
                f"{name} ({wiring})",
                claim,
                m["turned"],
                fmt(m["closest_approach"]),
                " → ".join(
                    f"{m[k]:.2f}"
                    for k in ("free_speed", "start_speed", "speed_at_closest", "final_speed")
                ),
                fmt(m["final_bearing_deg"], 0, "°"),
                "yes" if m["came_to_rest"] else "no",
                "yes" if m["agrees_with_paper"] else "**no**",
            ]
        )
    x, y, r = s.stimulus
    body = "\n".join(
        [
            "Each wiring drove the default robot, reduced to its two target sensors, for up to "
            f"{s.seconds:.0f} s in an open {s.arena[0]:g} m × {s.arena[1]:g} m world without "
            "walls, "
            f"from ({s.start[0]:g}, {s.start[1]:g}) heading {s.start[2]:g}°, with one stimulus "
            f"(radius {r:g} m) at ({x:g}, {y:g}): ahead and to the left, seen by the left sensor "
            "only. A run ends early if the robot comes to rest next to the stimulus (it is then "
            "gathered). Weights are the presets' (`huntgather presets`); the panels show the runs "
            "and the wiring diagrams.",
            "",
            table(
                [
                    "wiring",
                    "the paper says",
                    "first turn",
                    "closest approach (m)",
                    "speed (m/s): free → start → closest → end",
                    "final bearing",
                    "came to rest",
                    "agrees",
                ],
                rows,
                "lllrrrll",
            ),
            "",
            "'Free' is the speed with nothing in view (the biases alone). "
            "Closest approach is from the front of the body to the stimulus's edge (0: it drove "
            "onto it). Bearing is the stimulus's direction from the axle relative to the heading, "
            "left positive; beyond ±45° it is out of the sensors' view. 'First turn' is the sign "
            f"of the heading change over the first {s.turn_window:g} s relative to the stimulus.",
        ]
    )
    return Section(
        KEY, TITLE, PAPER, body, ["fig1_runs.png", "fig1_networks.png"], jsonable(metrics)
    )
