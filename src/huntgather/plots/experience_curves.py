"""Learning curves against experience: score over simulator steps and over wall time."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from huntgather.plots.trajectory import save

COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e")


def plot_experience(curves: dict[str, list[list[dict]]], bar: float, path: Path) -> Path:
    """One line per method and seed, score against steps (left) and wall seconds (right).

    Args:
        curves: method -> one curve per seed, each a list of {"steps", "wall", "score"}.
        bar: the score to reach, drawn dashed.
        path: where the PNG goes.
    """
    fig = Figure(figsize=(11, 4.2), layout="constrained")
    by_steps, by_wall = fig.subplots(1, 2, sharey=True)
    for colour, (name, runs) in zip(COLOURS, curves.items(), strict=False):
        for i, curve in enumerate(runs):
            label = name if i == 0 else None
            steps = [c["steps"] for c in curve]
            wall = [max(c["wall"], 1e-3) for c in curve]
            scores = [c["score"] for c in curve]
            by_steps.plot(steps, scores, marker="o", ms=3, color=colour, label=label, alpha=0.85)
            by_wall.plot(wall, scores, marker="o", ms=3, color=colour, alpha=0.85)
    for ax, xlabel in (
        (by_steps, "experience (10 ms simulator steps)"),
        (by_wall, "wall time (s)"),
    ):
        ax.axhline(bar, ls="--", color="0.3", lw=1)
        ax.set_xscale("log")
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
    by_steps.annotate(
        "paper-fig2",
        (by_steps.get_xlim()[0], bar),
        xytext=(4, 4),
        textcoords="offset points",
        fontsize=8,
        color="0.3",
    )
    by_steps.set_ylabel("gathered − collisions per minute")
    by_steps.legend(fontsize=8, loc="lower right")
    fig.suptitle("score in unseen random worlds against the experience used to train", fontsize=10)
    return save(fig, path)
