"""Fig 3: the linear hunt-and-gather robot's failures, searched for and counted.

The paper shows four screen dumps of `paper-fig2` going wrong: (a, c) regions never explored
so no target is found, (b) stopping too far from a target with an obstacle between, (d) a
collision when a target lies close to an obstacle. Here random layouts are run in one batch,
every episode is classified (huntgather.experiments.analysis), the first cases of each kind
are drawn, and the report says how often each failure happens.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from huntgather.config import DiscObstacle, TargetConfig
from huntgather.evaluate.intervals import wilson_interval
from huntgather.experiments.analysis import FAILURES, classify
from huntgather.experiments.base import Progress, Section
from huntgather.plots.trajectory import plot_episodes, save
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import load_robot
from huntgather.sim.runner import run_batch
from huntgather.sim.world import World, load_world

KEY = "fig3"
#: Rough seconds it takes here, so that the slowest experiments are started first.
COST = 17
TARGET_RADIUS = 0.04
TITLE = "Fig 3 — pathological cases of the linear robot, found and counted"
PAPER = (
    "Depending on the initial state of the robot, there will usually be some regions of the "
    "environment that remain unexplored. This may mean that the robot will wander about without "
    "locating a target. Figures 3(a) and (c) illustrate this difficulty. In Figure 3(b) the "
    "vehicle stops at a target but too far away from the target and with an obstacle "
    "intervening. [...] Figure 3(d) illustrates another problem when obstacles and targets are "
    "in close proximity. The target sensor has attracted the robot too close to an obstacle "
    "causing a collision."
)


@dataclass(frozen=True)
class Settings:
    """What the search runs: two families of random layouts, one seed per world."""

    controller: str = "paper-fig2"
    worlds: int = 200
    seconds: float = 60.0
    first_seed: int = 3000
    obstacles: int = 6
    targets: int = 3
    #: Gap between a target and the obstacle it is put beside, in the second family (m).
    beside_gap: tuple[float, float] = (0.02, 0.2)


FAMILIES = {
    "random": "obstacles and targets placed at random, at least 0.3 m apart",
    "beside": "every target placed 0.02–0.2 m from an obstacle's edge",
}


def random_world(settings: Settings) -> World:
    """The first family: the run's seed places everything."""
    return load_world(
        {
            "name": "fig3-random",
            "arena": {"width": 4.0, "height": 4.0},
            "random": {"obstacles": settings.obstacles, "targets": settings.targets},
        }
    )


def beside_world(settings: Settings, seed: int) -> World:
    """The second family: random disc obstacles, each target just beside one of them."""
    rng = np.random.default_rng(seed)
    base = load_world(
        {
            "name": "fig3-beside",
            "arena": {"width": 4.0, "height": 4.0},
            "random": {"obstacles": settings.obstacles, "targets": 0},
        }
    ).populate(rng)
    discs = [o for o in base.config.obstacles if isinstance(o, DiscObstacle)]
    targets: list[TargetConfig] = []
    while len(targets) < settings.targets:
        ob = discs[int(rng.integers(len(discs)))]
        gap = float(rng.uniform(*settings.beside_gap))
        ang = float(rng.uniform(0.0, 2.0 * np.pi))
        reach = ob.radius + gap + TARGET_RADIUS
        x, y = ob.x + reach * math.cos(ang), ob.y + reach * math.sin(ang)
        clear = all(math.dist((x, y), (o.x, o.y)) > o.radius + TARGET_RADIUS for o in discs)
        inside = min(x, y) > 0.1 and max(x, y) < 3.9
        if clear and inside and math.dist((x, y), base.start[:2]) > 0.5:
            targets.append(TargetConfig(x=x, y=y))
    return World(base.config.model_copy(update={"targets": targets}))


def run(
    out_dir: Path, progress: Progress | None = None, settings: Settings = Settings()
) -> Section:
    """Search both layout families for each failure, draw the first cases, count them all."""
    say = progress or (lambda _msg: None)
    robot = load_robot()
    net = load_controller(settings.controller)
    seeds = list(range(settings.first_seed, settings.first_seed + settings.worlds))
    results: dict[str, list] = {}
    for family in FAMILIES:
        say(f"{settings.controller} in {settings.worlds} '{family}' worlds")
        worlds = (
            [random_world(settings)] * len(seeds)
            if family == "random"
            else [beside_world(settings, s) for s in seeds]
        )
        episodes = run_batch(worlds, robot, net, settings.seconds, seeds)
        results[family] = [(ep, classify(ep, robot)) for ep in episodes]
    say("drawing the cases found")
    figures, notes = _draw_cases(results, robot, out_dir)
    metrics: dict = {
        "worlds_per_family": settings.worlds,
        "seconds": settings.seconds,
        "seeds": [seeds[0], seeds[-1]],
        "controller": settings.controller,
    }
    header = (
        "| failure | what the classifier looks for | "
        + " | ".join(f"{f}: rate (95 % CI)" for f in FAMILIES)
        + " |"
    )
    rows = [header, "|---|---|" + "---:|" * len(FAMILIES)]
    for kind, text in FAILURES.items():
        cells = []
        for family, pairs in results.items():
            hits = [ep.seed for ep, found in pairs if any(f.kind == kind for f in found)]
            n, k = len(pairs), len(hits)
            lo, hi = wilson_interval(k, n)
            cells.append(f"{k}/{n} = {k / n:.1%} ({lo:.1%} – {hi:.1%})")
            metrics.setdefault(family, {})[kind] = {
                "count": k,
                "rate": k / n,
                "ci95": [lo, hi],
                "example_seeds": hits[:5],
            }
        rows.append(f"| {kind} | {text} | " + " | ".join(cells) + " |")
    cells = []
    for family, pairs in results.items():
        k = sum(
            1
            for _, found in pairs
            if any(f.kind == "halted-short" and "line of sight" in f.detail for f in found)
        )
        lo, hi = wilson_interval(k, len(pairs))
        cells.append(f"{k}/{len(pairs)} = {k / len(pairs):.1%} ({lo:.1%} – {hi:.1%})")
        metrics[family]["halted-short-line-of-sight"] = {"count": k, "ci95": [lo, hi]}
    rows.append(
        "| … of which blocked | halted short with an obstacle on the straight line from the "
        "robot's front to the target, as in the paper's Fig 3b | " + " | ".join(cells) + " |"
    )
    summary = []
    for family, pairs in results.items():
        eps = [ep for ep, _ in pairs]
        gathered = float(np.mean([ep.metrics["gathered"] > 0 for ep in eps]))
        clean = sum(1 for _, found in pairs if not found)
        metrics[family]["gathered_any"] = gathered
        metrics[family]["clean"] = clean
        metrics[family]["collisions_per_minute"] = float(
            np.mean([ep.metrics["collisions_per_minute"] for ep in eps])
        )
        summary.append(
            f"- **{family}** ({FAMILIES[family]}): at least one target gathered in "
            f"{gathered:.0%} of the worlds; {clean} of {len(eps)} episodes showed none of "
            f"these failures; {metrics[family]['collisions_per_minute']:.2f} collisions a minute."
        )
    body = "\n".join(
        [
            f"`{settings.controller}` ran for {settings.seconds:.0f} s in {settings.worlds} random "
            f"4 m × 4 m worlds of each family ({settings.obstacles} obstacles, {settings.targets} "
            f"targets; seeds {seeds[0]}–{seeds[-1]}). Every episode was classified automatically "
            "(`huntgather.experiments.analysis.classify`); the figure shows the first case of each "
            "kind found. "
            "An episode may show more than one failure.",
            "",
            *rows,
            "",
            *summary,
            "",
            "The cases drawn:",
            "",
            *notes,
        ]
    )
    return Section(KEY, TITLE, PAPER, body, figures, metrics)


def _draw_cases(results: dict[str, list], robot, out_dir: Path) -> tuple[list[str], list[str]]:
    """Panels (a)-(d) in the paper's order, from whichever family shows each case first.

    Returns the figure files and one line per panel saying what it shows.
    """
    wanted = [
        ("unexplored", 0, "a"),
        ("halted-short", 0, "b"),
        ("unexplored", 1, "c"),
        ("target-collision", 0, "d"),
    ]
    panels, notes = [], []
    for kind, nth, letter in wanted:
        cases = [
            (ep, f)
            for pairs in results.values()
            for ep, found in pairs
            for f in found
            if f.kind == kind
        ]
        if len(cases) > nth:
            ep, f = cases[nth]
            family = ep.world.config.name.removeprefix("fig3-")
            panels.append((ep, f"({letter}) {kind} — {family}, seed {ep.seed}"))
            notes.append(
                f"- ({letter}) {kind}, '{family}' world, seed {ep.seed}: "
                f"{f.detail} (at {f.time:.1f} s)."
            )
        else:
            notes.append(f"- ({letter}) {kind}: no case found in these worlds.")
    if not panels:
        return [], notes
    save(plot_episodes(panels, robot, ncols=2), out_dir / "fig3_failures.png")
    return ["fig3_failures.png"], notes
