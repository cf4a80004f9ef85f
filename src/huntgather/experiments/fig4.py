"""Fig 4: threshold units — too weak a target response (a), and the corrected wiring (b).

Both presets run in the same random worlds in one batch. Besides targets gathered, each run's
"pass-throughs" are counted: times the front of the body came within ``near`` of a target's
edge and then left beyond ``far`` without gathering it, which is what the paper's Fig 4a shows
("start to turn towards the stimulus but then continue through the area"). The panels show
one world where the weak robot passes through a target that the corrected one stops at.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from huntgather.experiments.base import Progress, Section, fmt, jsonable, quiet, table
from huntgather.plots.trajectory import plot_episodes, save
from huntgather.plots.wiring import plot_network
from huntgather.sim.episode import Episode
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import Robot, load_robot
from huntgather.sim.runner import run_batch
from huntgather.sim.world import load_world

KEY = "fig4"
TITLE = "Fig 4 — using threshold units"
PAPER = (
    "This vehicle does not respond strongly enough to the target stimulus. Figure 4(a) shows "
    "the robot start to turn towards the stimulus but then continue through the area. This is "
    "corrected in the robot illustrated in Figure 4(b) by increasing the strength of the "
    "connections to the target sensors. Crossed excitory connections are also introduced to "
    "ensure that the increased inhibitory value does not saturate the threshold while the robot "
    "is still too far away from the target."
)


@dataclass(frozen=True)
class Settings:
    """The two presets, the random worlds they share, and the pass-through distances."""

    weak: str = "paper-fig4a"
    strong: str = "paper-fig4b"
    worlds: int = 100
    seconds: float = 45.0
    first_seed: int = 0
    obstacles: int = 6
    targets: int = 3
    #: A pass-through: the front came within `near` (m) of a target's edge, then left beyond `far`.
    near: float = 0.3
    far: float = 0.6
    #: World drawn in the panels: seed 0 is the first where the weak robot passes through a target
    #: that the corrected one gathers first (it passes two). If a retuned preset no longer fits
    #: there, the first world that does is drawn instead.
    panel_seed: int = 0


def pass_throughs(episode: Episode, robot: Robot, near: float, far: float) -> tuple[list, int]:
    """Pass-throughs [(target index, time)] and the number of approaches within `near`.

    Static targets only (their place is known); a target stops counting once gathered.
    """
    fx, fy = robot.front(episode.poses)
    gathered = {e.index: e.time for e in episode.events_of("gather")}
    passes, approaches = [], 0
    for j, t in enumerate(episode.world.config.targets):
        if t.velocity is not None or t.waypoints is not None:
            continue
        gap = np.hypot(fx - t.x, fy - t.y) - t.radius
        if j in gathered:
            gap = gap[: int(np.searchsorted(episode.times, gathered[j])) + 1]
        state = np.where(gap <= near, 1, np.where(gap > far, -1, 0))
        last = np.where(state != 0, np.arange(len(state)), 0)
        np.maximum.accumulate(last, out=last)
        held = state[last]  # the last decided state: 1 near, -1 far, 0 not yet either
        approaches += int(np.sum((held[1:] == 1) & (held[:-1] != 1)) + (held[0] == 1))
        left = np.flatnonzero((held[:-1] == 1) & (held[1:] == -1)) + 1
        passes += [(j, float(episode.times[k])) for k in left]
    return passes, approaches


def _summary(episodes: Sequence[Episode], counted: list[tuple[list, int]]) -> dict:
    """Totals and means for one controller over the worlds."""
    n = len(episodes)
    firsts = [
        e.metrics["first_gather_time"]
        for e in episodes
        if e.metrics["first_gather_time"] is not None
    ]
    passes = sum(len(p) for p, _ in counted)
    approaches = sum(a for _, a in counted)
    return {
        "gathered": sum(e.metrics["gathered"] for e in episodes),
        "targets": sum(e.metrics["targets"] for e in episodes),
        "worlds_with_gather": sum(e.metrics["gathered"] > 0 for e in episodes),
        "pass_throughs": passes,
        "approaches": approaches,
        "pass_fraction": passes / approaches if approaches else None,
        "worlds_with_pass": sum(bool(p) for p, _ in counted),
        "collisions": sum(e.metrics["collisions"] for e in episodes),
        "median_first_gather": float(np.median(firsts)) if firsts else None,
        "mean_coverage": float(np.mean([e.metrics["coverage"] for e in episodes])),
        "pass_throughs_per_world": passes / n,
        "gathered_per_world": sum(e.metrics["gathered"] for e in episodes) / n,
    }


def _panel_index(weak: list, strong: Sequence[Episode], seeds: list[int], s: Settings) -> int:
    """The world to draw: the weak robot passes a target the strong one gathers first."""

    def fits(i: int) -> bool:
        gathers = strong[i].events_of("gather")
        return bool(gathers) and any(j == gathers[0].index for j, _ in weak[i][0])

    if s.panel_seed in seeds and fits(seeds.index(s.panel_seed)):
        return seeds.index(s.panel_seed)
    return next((i for i in range(len(seeds)) if fits(i)), 0)


def run(
    out_dir: Path, progress: Progress | None = None, settings: Settings = Settings()
) -> Section:
    """Run both presets in the same worlds, count gathers and pass-throughs, draw one world."""
    say = quiet(progress)
    s = settings
    robot = load_robot()
    weak, strong = load_controller(s.weak), load_controller(s.strong)
    world = load_world(
        {"name": "fig4-random", "random": {"obstacles": s.obstacles, "targets": s.targets}}
    )
    seeds = list(range(s.first_seed, s.first_seed + s.worlds))
    say(f"running {s.weak} and {s.strong} in {s.worlds} worlds each")
    eps = run_batch(
        [world] * (2 * s.worlds),
        robot,
        [weak] * s.worlds + [strong] * s.worlds,
        s.seconds,
        seeds * 2,
    )
    eps_weak, eps_strong = eps[: s.worlds], eps[s.worlds :]
    say("counting pass-throughs")
    c_weak = [pass_throughs(e, robot, s.near, s.far) for e in eps_weak]
    c_strong = [pass_throughs(e, robot, s.near, s.far) for e in eps_strong]
    summary = {s.weak: _summary(eps_weak, c_weak), s.strong: _summary(eps_strong, c_strong)}

    say("drawing")
    i = _panel_index(c_weak, eps_strong, seeds, s)
    passed = [j for j, _ in c_weak[i][0]]
    fig = plot_episodes(
        [
            (eps_weak[i], f"(a) {s.weak}: passes through, seed {seeds[i]}"),
            (eps_strong[i], f"(b) {s.strong}: stops at targets, seed {seeds[i]}"),
        ],
        robot,
        ncols=2,
    )
    for ax in fig.axes[:2]:
        for j in sorted(set(passed)):
            t = eps_weak[i].world.config.targets[j]
            ax.add_patch(
                Circle(
                    (t.x, t.y),
                    t.radius + s.near,
                    fill=False,
                    ls=":",
                    lw=1.2,
                    ec="#d7191c",
                    zorder=7,
                )
            )
    save(fig, out_dir / "fig4_runs.png")
    wiring = Figure(figsize=(10.4, 3.6), layout="constrained")
    plot_network(weak, wiring.add_subplot(1, 2, 1))
    plot_network(strong, wiring.add_subplot(1, 2, 2))
    save(wiring, out_dir / "fig4_wiring.png")

    gw = np.array([e.metrics["gathered"] for e in eps_weak])
    gs = np.array([e.metrics["gathered"] for e in eps_strong])
    paired = {
        "strong_more": int(np.sum(gs > gw)),
        "weak_more": int(np.sum(gw > gs)),
        "same": int(np.sum(gs == gw)),
    }
    rows = []
    for name, m in summary.items():
        rows.append(
            [
                f"`{name}`",
                f"{m['gathered']}/{m['targets']}",
                m["worlds_with_gather"],
                m["approaches"],
                m["pass_throughs"],
                fmt(m["pass_fraction"]),
                m["collisions"],
                fmt(m["median_first_gather"], 1),
                f"{100 * m['mean_coverage']:.1f}%",
            ]
        )
    body = "\n".join(
        [
            f"`{s.weak}` and `{s.strong}` each ran for up to {s.seconds:.0f} s in the same "
            f"{s.worlds} random 4 m × 4 m worlds ({s.obstacles} obstacles, {s.targets} targets; "
            f"seeds {seeds[0]}–{seeds[-1]}), all in one batch. An *approach* is the front of the "
            f"body coming within {s.near:g} m of a target's edge; a *pass-through* is an approach "
            f"followed by leaving beyond {s.far:g} m without gathering that target.",
            "",
            table(
                [
                    "controller",
                    "gathered",
                    "worlds with a gather",
                    "approaches",
                    "pass-throughs",
                    "pass-throughs per approach",
                    "collisions",
                    "median first gather (s)",
                    "mean coverage",
                ],
                rows,
            ),
            "",
            f"Paired by world: `{s.strong}` gathered more in {paired['strong_more']} worlds, "
            f"fewer in {paired['weak_more']}, the same in {paired['same']}. The panels show world "
            f"{seeds[i]}: the dotted ring ({s.near:g} m from the edge) marks the target(s) "
            f"`{s.weak}` passed through.",
        ]
    )
    metrics = {
        "settings": vars(s),
        "summary": summary,
        "paired": paired,
        "panel_seed": seeds[i],
        "panel_pass_throughs": c_weak[i][0],
    }
    return Section(KEY, TITLE, PAPER, body, ["fig4_runs.png", "fig4_wiring.png"], jsonable(metrics))
