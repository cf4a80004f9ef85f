"""Shared pieces of the teaching experiments (Figs 5 and 6, and the training-length study).

Evaluating many taught networks on the same worlds in one batch, and the usual figure layouts.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from huntgather.evaluate.evaluation import run_seeds
from huntgather.plots.demonstration import draw_demonstration
from huntgather.plots.teaching import plot_error_trace, plot_weight_history
from huntgather.plots.trajectory import draw_episode, save
from huntgather.sim.episode import Episode
from huntgather.sim.network import Network
from huntgather.sim.robot import Robot
from huntgather.sim.world import PlacementError, World, load_world
from huntgather.teach.lesson import TeachingSession
from huntgather.teach.online import input_names


def random_worlds(obstacles: int, targets: int) -> World:
    """A 4 m x 4 m walled arena whose objects the run's seed places."""
    return load_world(
        {
            "name": "random",
            "arena": {"width": 4.0, "height": 4.0},
            "random": {"obstacles": obstacles, "targets": targets},
        }
    )


def evaluate(
    nets: Sequence[Network], world: World, robot: Robot, seconds: float, seeds: Sequence[int]
) -> list[dict[str, float]]:
    """Mean metrics of each network over the same seeded worlds, all in one batch.

    Raises:
        PlacementError: a seed's objects do not fit in the world.
    """
    rows = run_seeds(world, robot, nets, seconds, seeds)
    unplaced = [r["seed"] for r in rows if r["metrics"] is None]
    if unplaced:
        raise PlacementError(f"the objects of seed {unplaced[0]} do not fit in the world")
    out = []
    for i in range(len(nets)):
        metrics = [r["metrics"] for r in rows[i * len(seeds) : (i + 1) * len(seeds)]]
        out.append(
            {
                key: float(np.mean([m[key] for m in metrics]))
                for key in (
                    "gathered_per_minute",
                    "collisions_per_minute",
                    "coverage",
                    "longest_stall",
                )
            }
            | {"collision_free": float(np.mean([m["collisions"] == 0 for m in metrics]))}
        )
    return out


def first_collision(episode: Episode) -> float | None:
    """Time of the first collision, or None."""
    hits = episode.events_of("collision")
    return hits[0].time if hits else None


def panels(
    session: TeachingSession, robot: Robot, runs: Sequence[tuple[Episode, str]], path: Path
) -> None:
    """(a) the demonstration coloured by error, then one panel per autonomous run."""
    n = 1 + len(runs)
    fig = Figure(figsize=(4.6 * n, 4.9), layout="constrained")
    axes = fig.subplots(1, n)
    mappable = draw_demonstration(axes[0], session, robot, colour_by="error")
    axes[0].set_title(f"(a) demonstration: {len(session)} samples", fontsize=10)
    if mappable is not None:
        fig.colorbar(mappable, ax=axes[0], shrink=0.7, label="|ζ − V| before the update")
    for ax, (ep, title) in zip(axes[1:], runs, strict=True):
        draw_episode(ax, ep, robot)
        ax.set_title(title, fontsize=10)
    save(fig, path)


def learning_figure(session: TeachingSession, marks: dict[str, int], path: Path) -> None:
    """The error over the samples above the weights over the samples, with marked stops."""
    fig = Figure(figsize=(10, 7.5), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    plot_error_trace(session, ax=top, marks=marks)
    plot_weight_history(
        session.weights, session.bias, input_names(session.network), ax=bottom, marks=marks
    )
    save(fig, path)


def curve_figure(
    stops: Sequence[int],
    series: Mapping[str, Sequence[float]],
    ylabel: str,
    path: Path,
    title: str,
) -> None:
    """Performance against where training stopped, one line per series."""
    fig = Figure(figsize=(7.5, 4.2), layout="constrained")
    ax = fig.subplots()
    for label, values in series.items():
        ax.plot(stops, values, marker="o", ms=3.5, label=label)
    ax.set_xlabel("training stopped after this many samples")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, path)
